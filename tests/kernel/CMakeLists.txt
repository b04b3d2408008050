ft_add_gtest(test_projection SOURCES test_projection.cpp LABELS kernel)
ft_add_gtest(test_face_kernel SOURCES test_face_kernel.cpp LABELS kernel)

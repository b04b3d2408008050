ft_add_gtest(test_projection SOURCES test_projection.cpp LABELS kernel)

ft_add_gtest(test_face_detector SOURCES test_face_detector.cpp LABELS detect)

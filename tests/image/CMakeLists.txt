ft_add_gtest(test_gray_image SOURCES test_gray_image.cpp LABELS image)

ft_add_gtest(test_gray_image SOURCES test_gray_image.cpp LABELS image)
ft_add_gtest(test_colour_image SOURCES test_colour_image.cpp LABELS image)

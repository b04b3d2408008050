target_sources(ft_core PRIVATE gray_image.cpp colour_image.cpp)

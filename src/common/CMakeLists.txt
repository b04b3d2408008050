target_sources(ft_core PRIVATE model_locator.cpp )

target_sources(ft_core PRIVATE tracker.cpp )

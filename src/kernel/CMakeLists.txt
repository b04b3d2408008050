target_sources(ft_core PRIVATE rotation.cpp projection.cpp)

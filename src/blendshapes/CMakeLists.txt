target_sources(ft_core PRIVATE blendshape_set.cpp blendshape_estimator.cpp)

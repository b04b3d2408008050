target_sources(ft_core PRIVATE candide_model.cpp correspondence.cpp face_basis.cpp)

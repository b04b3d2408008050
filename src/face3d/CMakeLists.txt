target_sources(ft_core PRIVATE candide_model.cpp correspondence.cpp face_basis.cpp landmark_geometry.cpp learned_landmarks.cpp learned_stage_landmarks.cpp)

target_sources(ft_core PRIVATE face_detector.cpp cnn_face_detector.cpp)

target_sources(ft_core PRIVATE camera_mode.cpp decode.cpp fake_camera.cpp reconnecting_source.cpp v4l2_camera.cpp)

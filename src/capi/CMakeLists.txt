target_sources(ft_core PRIVATE capi_info.cpp state_map.cpp capi_mouse.cpp capi_tracker.cpp capi_camera.cpp capi_output.cpp firewall.cpp)

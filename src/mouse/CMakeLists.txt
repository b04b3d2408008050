target_sources(ft_core PRIVATE gesture_detector.cpp head_mouse.cpp hid_report.cpp hid_sink.cpp mouse_config.cpp
               mouse_sink.cpp pointer_frame.cpp pointer_mapper.cpp uinput_sink.cpp)

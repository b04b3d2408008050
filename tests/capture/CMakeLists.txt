ft_add_gtest(test_camera_mode SOURCES test_camera_mode.cpp LABELS capture)
ft_add_gtest(test_capture_decode SOURCES test_decode.cpp LABELS capture)
ft_add_gtest(test_v4l2_faults SOURCES test_v4l2_faults.cpp LABELS capture)
ft_add_gtest(test_reconnecting_source SOURCES test_reconnecting_source.cpp LABELS capture)

ft_add_gtest(test_mouse_mapping SOURCES test_mouse_mapping.cpp LABELS mouse)
ft_add_gtest(test_mouse_gestures SOURCES test_mouse_gestures.cpp LABELS mouse)
ft_add_gtest(test_mouse_reports SOURCES test_mouse_reports.cpp LABELS mouse)
ft_add_gtest(test_mouse_sinks SOURCES test_mouse_sinks.cpp LABELS mouse)

ft_add_gtest(test_state_concurrency SOURCES test_state_concurrency.cpp LABELS "tracker;tsan" LIBS facetrack)
ft_add_gtest(test_camera_pipeline SOURCES test_camera_pipeline.cpp LABELS "tracker;capture")
ft_add_gtest(test_camera_threads SOURCES test_camera_threads.cpp LABELS "tracker;capture;tsan")
ft_add_gtest(test_camera_soak SOURCES test_camera_soak.cpp LABELS "tracker;capture")

ft_add_gtest(test_state_concurrency SOURCES test_state_concurrency.cpp LABELS "tracker;tsan" LIBS facetrack)
ft_add_gtest(test_camera_pipeline SOURCES test_camera_pipeline.cpp LABELS "tracker;capture")

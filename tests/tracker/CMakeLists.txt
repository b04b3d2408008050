ft_add_gtest(test_state_concurrency SOURCES test_state_concurrency.cpp LABELS "tracker;tsan" LIBS facetrack)

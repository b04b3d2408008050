target_sources(ft_core PRIVATE tracker.cpp frame_worker.cpp camera_pipeline.cpp)

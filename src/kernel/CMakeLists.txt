target_sources(ft_core PRIVATE rotation.cpp projection.cpp ekf.cpp eye_closure.cpp face_kernel.cpp synthetic_sequence.cpp kernel_evaluation.cpp)

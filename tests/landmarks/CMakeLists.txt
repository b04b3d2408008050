ft_add_gtest(test_descriptor SOURCES test_descriptor.cpp LABELS landmarks)
ft_add_gtest(test_canvas_warp SOURCES test_canvas_warp.cpp LABELS landmarks)
ft_add_gtest(test_hot_loops SOURCES test_hot_loops.cpp LABELS landmarks)
ft_add_gtest(test_pts_io SOURCES test_pts_io.cpp LABELS landmarks)
ft_add_gtest(test_sdm_model SOURCES test_sdm_model.cpp LABELS landmarks)
ft_add_gtest(test_shape_prior SOURCES test_shape_prior.cpp LABELS landmarks)
ft_add_gtest(test_landmark_tracker SOURCES test_landmark_tracker.cpp LABELS landmarks)
ft_add_gtest(test_sdm_trainer SOURCES test_sdm_trainer.cpp LABELS landmarks)
ft_add_gtest(test_photometric SOURCES test_photometric.cpp LABELS landmarks)
ft_add_fuzzer(fuzz_landmark_model fuzz_landmark_model.cpp)
ft_add_gtest(test_tracker_landmarks SOURCES test_tracker_landmarks.cpp LABELS landmarks LIBS facetrack)

# The portable (non-AVX2) loops, which the CPUs here never take: the same tests
# with the AVX2 path switched off.
foreach(t test_descriptor test_canvas_warp test_hot_loops test_shape_prior)
  add_test(NAME ${t}.portable_loops COMMAND ${t})
  set_tests_properties(${t}.portable_loops PROPERTIES ENVIRONMENT FT_PORTABLE_LOOPS=1 LABELS "unit;landmarks"
                       TIMEOUT 600)
endforeach()
# On CPUs with AVX-512 the default run takes its loops; these runs keep the AVX2
# ones covered there.
foreach(t test_descriptor test_canvas_warp test_hot_loops)
  add_test(NAME ${t}.avx2_loops COMMAND ${t})
  set_tests_properties(${t}.avx2_loops PROPERTIES ENVIRONMENT FT_NO_AVX512=1 LABELS "unit;landmarks" TIMEOUT 600)
endforeach()
ft_add_gtest(test_turned_heads SOURCES test_turned_heads.cpp LABELS landmarks)

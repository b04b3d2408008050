ft_add_gtest(test_projection SOURCES test_projection.cpp LABELS kernel)
ft_add_gtest(test_face_kernel SOURCES test_face_kernel.cpp LABELS kernel)
# CLI end-to-end tests of synth and fit; only when the CLI is built.
if(TARGET facetrack_cli)
  foreach(c synth_files fit_follows_truth fit_bad_input fit_crlf_and_bad_cell fit_jaw_convention kernel_eval_options)
    add_test(NAME cli.fit.${c}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_fit_cli.sh $<TARGET_FILE:facetrack_cli> ${c})
    set_tests_properties(cli.fit.${c} PROPERTIES LABELS "cli;kernel" TIMEOUT 120)
  endforeach()
  foreach(c labelled_landmarks own_detector conventions bad_input learn_pts_dir record_replay stage_geometry)
    add_test(NAME cli.eval_pose.${c}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_eval_pose_cli.sh $<TARGET_FILE:facetrack_cli>
                     ${CMAKE_SOURCE_DIR}/tests/data/aflw2000 ${c})
    set_tests_properties(cli.eval_pose.${c} PROPERTIES LABELS "cli;kernel" TIMEOUT 300)
  endforeach()
endif()
ft_add_gtest(test_tracker_kernel SOURCES test_tracker_kernel.cpp LABELS kernel LIBS facetrack)
ft_add_gtest(test_eye_closure SOURCES test_eye_closure.cpp LABELS kernel LIBS facetrack)

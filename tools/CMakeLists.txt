# The `facetrack` CLI. Each subcommand is one file tools/cli/cmd_<name>.cpp;
# add it to FT_CLI_SOURCES below.
set(FT_CLI_SOURCES
  cli/main.cpp
  cli/cmd_bench_landmarks.cpp
  cli/cmd_eval_landmarks.cpp
  cli/cmd_landmarks.cpp
  cli/cmd_train.cpp
  cli/state_csv.cpp
  cli/cmd_fit.cpp
  cli/cmd_synth.cpp
  cli/cmd_kernel_eval.cpp
  cli/pose_labels.cpp
  cli/kernel_config_args.cpp
  cli/cmd_eval_pose.cpp
  cli/cmd_eval_turns.cpp
  cli/cmd_turn_stills.cpp
  cli/cmd_learn_geometry.cpp
  cli/frame_source.cpp
  cli/cmd_mouse.cpp
  cli/state_csv_reader.cpp
  cli/pnm_stream.cpp
  cli/cmd_decode.cpp
  cli/cmd_encode.cpp
  cli/overlay.cpp
  cli/cmd_track.cpp
  cli/cmd_bench_send.cpp
  cli/cmd_eval_blinks.cpp
)
add_executable(facetrack_cli ${FT_CLI_SOURCES})
set_target_properties(facetrack_cli PROPERTIES OUTPUT_NAME facetrack)
target_include_directories(facetrack_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(facetrack_cli PRIVATE ft_core)
target_compile_options(facetrack_cli PRIVATE ${FT_WARNINGS})
target_compile_definitions(facetrack_cli PRIVATE FT_SOURCE_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
install(TARGETS facetrack_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

ft_add_gtest(test_mouse_mapping SOURCES test_mouse_mapping.cpp LABELS mouse)
ft_add_gtest(test_mouse_gestures SOURCES test_mouse_gestures.cpp LABELS mouse)
ft_add_gtest(test_mouse_reports SOURCES test_mouse_reports.cpp LABELS mouse)
ft_add_gtest(test_mouse_sinks SOURCES test_mouse_sinks.cpp LABELS mouse)
ft_add_gtest(test_mouse_capi SOURCES test_mouse_capi.cpp LABELS mouse)
ft_add_gtest(test_mouse_threads SOURCES test_mouse_threads.cpp LABELS "mouse;tsan")
# The CLI run needs the tools (the sanitizer builds leave them out).
if(TARGET facetrack_cli)
  ft_add_gtest(test_mouse_cli SOURCES test_mouse_cli.cpp LABELS "mouse;cli")
  target_compile_definitions(test_mouse_cli PRIVATE FT_CLI_PATH="$<TARGET_FILE:facetrack_cli>")
  add_dependencies(test_mouse_cli facetrack_cli)
endif()
# Tests that skip when this machine cannot run them (uinput present; no pose
# stages built) are reported as skipped, not passed.
set_tests_properties(MouseSinks.UinputOnThisMachine PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
if(TARGET facetrack_cli)
  set_tests_properties(MouseCli.PointerFollowsTheHeadOnTrackedFrames MouseCli.NoEyeClickOnTheBundledClip
                       MouseCli.AMissingSinkFailsWithItsReason PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()
ft_add_gtest(test_mouse_camera SOURCES test_mouse_camera.cpp LABELS "mouse;tsan")

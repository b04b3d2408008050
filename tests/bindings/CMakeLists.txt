# Binding tests (label "bindings"): the header-consistency check of both
# bindings, the Python package's pytest suite and the C# suite (mcs + mono),
# the last two against the library just built. They load the shared library, so
# they run in the plain build only (not under the sanitizer builds).
find_program(FT_PYTHON3 python3)
find_program(FT_MCS mcs)
find_program(FT_MONO mono)

add_test(NAME bindings.header_consistency
         COMMAND ${FT_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_header_consistency.py)
set_tests_properties(bindings.header_consistency PROPERTIES LABELS "bindings")

if(FT_SANITIZE OR NOT BUILD_SHARED_LIBS)
  return()
endif()

add_test(NAME bindings.python
         COMMAND ${FT_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/bindings/python/tests)
set_tests_properties(bindings.python PROPERTIES LABELS "bindings" TIMEOUT 300
  ENVIRONMENT "FACETRACK_LIBRARY=$<TARGET_FILE:facetrack>")

add_test(NAME bindings.csharp
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_csharp_tests.sh ${CMAKE_SOURCE_DIR}/bindings/csharp
                 ${CMAKE_CURRENT_BINARY_DIR} ${FT_MCS} ${FT_MONO})
set_tests_properties(bindings.csharp PROPERTIES LABELS "bindings" TIMEOUT 300
  ENVIRONMENT "FACETRACK_LIBRARY=$<TARGET_FILE:facetrack>;FT_FACE_PTS=${CMAKE_SOURCE_DIR}/tests/data/lfpw_image_0001.pts")

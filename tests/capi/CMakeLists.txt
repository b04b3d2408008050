# Bad-input tests of the C ABI, written in C: one ctest test per case.
add_executable(test_capi_bad_input test_capi_bad_input.c)
target_link_libraries(test_capi_bad_input PRIVATE facetrack)
set_target_properties(test_capi_bad_input PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(test_capi_bad_input PRIVATE -Wall -Wextra -Werror)
execute_process(COMMAND sed -n "s/^CASE(\\([a-z0-9_]*\\)).*/\\1/p" ${CMAKE_CURRENT_SOURCE_DIR}/test_capi_bad_input.c
                OUTPUT_VARIABLE cases OUTPUT_STRIP_TRAILING_WHITESPACE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS test_capi_bad_input.c)
string(REPLACE "\n" ";" cases "${cases}")
foreach(c ${cases})
  add_test(NAME capi.bad_input.${c} COMMAND test_capi_bad_input ${c})
  set_tests_properties(capi.bad_input.${c} PROPERTIES LABELS "unit;capi")
endforeach()

ft_add_gtest(test_capi_state SOURCES test_capi_state.cpp LABELS capi LIBS facetrack)

# The public header compiles as strict C99 with every warning an error.
add_library(test_header_c99 OBJECT header_c99.c)
set_target_properties(test_header_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(test_header_c99 PRIVATE ${CMAKE_SOURCE_DIR}/include)
target_compile_options(test_header_c99 PRIVATE -Wall -Wextra -Wpedantic -Werror)

# ...and as C++ (it is included by C++ callers too).
add_library(test_header_cxx OBJECT header_cxx.cpp)
target_include_directories(test_header_cxx PRIVATE ${CMAKE_SOURCE_DIR}/include)
target_compile_options(test_header_cxx PRIVATE -Wall -Wextra -Wpedantic -Werror)

if(BUILD_SHARED_LIBS)
  add_test(NAME abi.exports_only_ft_symbols
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh $<TARGET_FILE:facetrack>)
  set_tests_properties(abi.exports_only_ft_symbols PROPERTIES LABELS "abi")
endif()

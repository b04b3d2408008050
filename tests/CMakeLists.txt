find_package(GTest REQUIRED)
include(GoogleTest)

# ft_add_gtest(NAME SOURCES... [LABELS ...]): a GoogleTest binary on ft_core,
# each TEST registered with ctest. Stage folders call this from their own
# tests/<stage>/CMakeLists.txt.
function(ft_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ft_core GTest::gtest_main ${ARG_LIBS})
  target_compile_options(${name} PRIVATE ${FT_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    FT_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data"
    FT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # Tests are found by scanning the sources at configure time (TEST/TEST_F),
  # so labels can be set on each one (the tsan and asan runs select by label).
  gtest_add_tests(TARGET ${name} SOURCES ${ARG_SOURCES} TEST_LIST found)
  set_tests_properties(${found} PROPERTIES LABELS "unit;${ARG_LABELS}" TIMEOUT 600)
  if("tsan" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY FT_TSAN_TARGETS ${name})
  endif()
endfunction()

foreach(dir capi image tracker abi fuzz consumer detect landmarks face3d kernel capture mouse output bindings cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Build only what a sanitizer pass runs (scripts/run-tests.sh): the TSan pass
# builds `tsan_tests`, the libFuzzer pass `fuzz_targets`, not the whole tree.
get_property(tsan_targets GLOBAL PROPERTY FT_TSAN_TARGETS)
add_custom_target(tsan_tests DEPENDS ${tsan_targets})
get_property(fuzz_targets GLOBAL PROPERTY FT_FUZZ_TARGETS)
add_custom_target(fuzz_targets)
if(fuzz_targets)
  add_dependencies(fuzz_targets ${fuzz_targets})
endif()

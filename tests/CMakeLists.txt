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
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;${ARG_LABELS}")
endfunction()

foreach(dir capi image tracker abi fuzz consumer detect landmarks face3d kernel capture mouse bindings cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

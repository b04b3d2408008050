# libFuzzer targets, built with clang in the fuzz build (FT_BUILD_FUZZERS=ON).
# ft_add_fuzzer(NAME SOURCE [CORPUS_DIR]) registers a bounded run with ctest.
function(ft_add_fuzzer name source)
  if(NOT FT_BUILD_FUZZERS)
    return()
  endif()
  add_executable(${name} ${source})
  set_property(GLOBAL APPEND PROPERTY FT_FUZZ_TARGETS ${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ft_core)
  target_compile_definitions(${name} PRIVATE FT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME fuzz.${name} COMMAND ${name} -max_total_time=${FT_FUZZ_SECONDS} -rss_limit_mb=2048
                                     -print_final_stats=1)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz" TIMEOUT 600)
endfunction()
set(FT_FUZZ_SECONDS 30 CACHE STRING "Seconds per fuzz target in the bounded ctest run")

ft_add_fuzzer(fuzz_push_frame fuzz_push_frame.cpp)
ft_add_fuzzer(fuzz_sender fuzz_sender.cpp)

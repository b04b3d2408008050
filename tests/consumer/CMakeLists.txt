# Installs the built library into a scratch prefix, then builds and runs a tiny
# program against it twice: once through find_package(facetrack), once through
# pkg-config. Runs only in the plain (non-sanitizer) build.
if(NOT FT_SANITIZE)
  add_test(NAME consumer.installed_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}
                   ${CMAKE_COMMAND})
  set_tests_properties(consumer.installed_package PROPERTIES LABELS "consumer" TIMEOUT 300)
endif()

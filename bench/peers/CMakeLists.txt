# Benchmark-only build of the OpenCV Facemark peers (not part of libfacetrack).
# bench/peers/peers.sh configures it into build-peers/.
cmake_minimum_required(VERSION 3.25)
project(facetrack_peers LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect videoio face)
add_executable(facemark_peer facemark_peer.cpp)
target_link_libraries(facemark_peer PRIVATE ${OpenCV_LIBS})
target_compile_options(facemark_peer PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# facetrack's own tracking loop through its public C ABI, when a facetrack build
# (FACETRACK_BUILD, holding libfacetrack) is given.
set(FACETRACK_BUILD "" CACHE PATH "facetrack build directory with libfacetrack")
if(FACETRACK_BUILD)
  find_library(FACETRACK_LIB facetrack PATHS ${FACETRACK_BUILD} NO_DEFAULT_PATH NO_CACHE)
  if(FACETRACK_LIB)
    add_executable(facetrack_track facetrack_track.cpp)
    target_include_directories(facetrack_track PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../include)
    target_link_libraries(facetrack_track PRIVATE ${FACETRACK_LIB} ${OpenCV_LIBS})
    set_target_properties(facetrack_track PROPERTIES BUILD_RPATH ${FACETRACK_BUILD})
    target_compile_options(facetrack_track PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  else()
    message(STATUS "no libfacetrack in ${FACETRACK_BUILD}: facetrack_track not built")
  endif()
endif()

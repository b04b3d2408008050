cmake_minimum_required(VERSION 3.25)
project(facetrack VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Real-time 3D face tracker for one webcam, behind a stable C ABI")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build libfacetrack as a shared library" ON)
option(FT_BUILD_TESTS "Build the tests" ON)
option(FT_BUILD_TOOLS "Build the facetrack CLI and tools" ON)
option(FT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
set(FT_SANITIZE "" CACHE STRING "Sanitizers for every target: '', 'address,undefined' or 'thread'")

include(GNUInstallDirs)

if(FT_SANITIZE)
  add_compile_options(-fsanitize=${FT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${FT_SANITIZE})
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect videoio calib3d face dnn)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBV4L2 REQUIRED IMPORTED_TARGET libv4l2)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
find_package(Threads REQUIRED)

set(FT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
set(FT_MODEL_INSTALL_DIR ${CMAKE_INSTALL_FULL_DATADIR}/facetrack)

# ft_core: every pipeline stage, compiled once, linked into the library, the
# CLI tools and the C++ unit tests. Stages add their sources from src/<stage>/.
add_library(ft_core OBJECT)
set_target_properties(ft_core PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(ft_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_compile_options(ft_core PRIVATE ${FT_WARNINGS})
target_compile_definitions(ft_core PUBLIC FT_BUILDING_LIBRARY
  PRIVATE FT_INSTALL_MODEL_DIR="${FT_MODEL_INSTALL_DIR}"
          FT_SOURCE_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
target_link_libraries(ft_core PUBLIC ${OpenCV_LIBS} Eigen3::Eigen PkgConfig::LIBV4L2 PkgConfig::HIDAPI
                      Threads::Threads ${CMAKE_DL_LIBS})

foreach(stage common image detect landmarks face3d kernel blendshapes tracker capture mouse output capi)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/CMakeLists.txt)
    add_subdirectory(src/${stage})
  endif()
endforeach()

# The public library: the C ABI over ft_core. Only ft_* symbols are exported.
add_library(facetrack $<TARGET_OBJECTS:ft_core>)
add_library(facetrack::facetrack ALIAS facetrack)
set_target_properties(facetrack PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                      PUBLIC_HEADER include/facetrack.h)
target_include_directories(facetrack PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(facetrack PRIVATE ${OpenCV_LIBS} Eigen3::Eigen PkgConfig::LIBV4L2 PkgConfig::HIDAPI
                      Threads::Threads ${CMAKE_DL_LIBS})
if(BUILD_SHARED_LIBS)
  target_link_options(facetrack PRIVATE
    "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/capi/facetrack.map" -Wl,--no-undefined)
  set_target_properties(facetrack PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/capi/facetrack.map)
else()
  target_compile_definitions(facetrack INTERFACE FT_STATIC_DEFINE)
  # C consumers of the static library link with a C linker: name the C++ runtime.
  target_link_libraries(facetrack INTERFACE stdc++ m)
endif()

if(FT_BUILD_TOOLS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()

if(FT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
    add_subdirectory(examples)
  endif()
endif()

# ---------------------------------------------------------------- install
include(CMakePackageConfigHelpers)
install(TARGETS facetrack EXPORT facetrackTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/facetrack)
install(EXPORT facetrackTargets NAMESPACE facetrack:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facetrack)
configure_package_config_file(cmake/facetrackConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/facetrackConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facetrack)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/facetrackConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/facetrackConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/facetrackConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facetrack)
if(BUILD_SHARED_LIBS)
  set(FT_PC_PRIVATE_LIBS "")
  set(FT_PC_REQUIRES_PRIVATE "")
else()
  set(FT_PC_PRIVATE_LIBS "-lstdc++ -lpthread -ldl")
  set(FT_PC_REQUIRES_PRIVATE "opencv4 libv4l2 hidapi-hidraw")
endif()
configure_file(cmake/facetrack.pc.in ${CMAKE_CURRENT_BINARY_DIR}/facetrack.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/facetrack.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# gyrorts: automated gyro RTS positioning service for fully mechanised coal faces.
cmake_minimum_required(VERSION 3.25)
project(gyrorts VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GYRORTS_WERROR "Treat warnings as errors" OFF)
option(GYRORTS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GYRORTS_BUILD_TESTS "Build the tests" ON)
option(GYRORTS_BUILD_BENCHMARKS "Build the benchmarks" ON)

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)
include(cmake/dependencies.cmake)
include(cmake/version.cmake)

add_subdirectory(geo)
add_subdirectory(drivers)
add_subdirectory(service)
add_subdirectory(api)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/load/CMakeLists.txt)
  add_subdirectory(tools/load)
endif()

if(GYRORTS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GYRORTS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

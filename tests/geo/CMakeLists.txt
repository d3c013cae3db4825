# tests/geo: unit tests of the geodetic core.
gyrorts_add_test(geo_tests LABEL unit
  SOURCES
    angles_test.cpp
    crs_test.cpp
    error_model_test.cpp
    free_station_test.cpp
    kalman_test.cpp
    monte_carlo_test.cpp
    orientation_test.cpp
    polar_test.cpp
    reductions_test.cpp
    statistics_test.cpp
  LIBS gyrorts_geo)

# Its own program: it replaces the global operator new to count heap allocations, and compiles
# the per-fix sources itself with EIGEN_RUNTIME_NO_MALLOC so that any Eigen heap allocation traps
# (eigen_assert made fatal in every build type).
gyrorts_add_test(geo_allocation_tests LABEL unit
  SOURCES allocation_test.cpp
    ${PROJECT_SOURCE_DIR}/geo/angles.cpp
    ${PROJECT_SOURCE_DIR}/geo/error_model.cpp
    ${PROJECT_SOURCE_DIR}/geo/kalman.cpp
    ${PROJECT_SOURCE_DIR}/geo/polar.cpp
    ${PROJECT_SOURCE_DIR}/geo/reductions.cpp
  LIBS Eigen3::Eigen)
target_include_directories(geo_allocation_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(geo_allocation_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(geo_allocation_tests PRIVATE
  -include ${CMAKE_CURRENT_SOURCE_DIR}/eigen_checks.hpp)

# The `gyrorts geo` command, compiled in directly so the test needs only the geo library.
gyrorts_add_test(geo_command_tests LABEL unit
  SOURCES geo_command_test.cpp ${PROJECT_SOURCE_DIR}/app/cli/geo_command.cpp
  LIBS gyrorts_geo gyrorts_cli nlohmann_json::nlohmann_json)

# crs::inverse against GeographicLib's TransverseMercatorProj, run as a child process.
gyrorts_add_test(geo_oracle_tests LABEL unit
  SOURCES crs_oracle_test.cpp
  LIBS gyrorts_geo Threads::Threads)

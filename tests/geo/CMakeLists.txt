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

# Its own program: it replaces the global operator new to count heap allocations.
gyrorts_add_test(geo_allocation_tests LABEL unit
  SOURCES allocation_test.cpp
  LIBS gyrorts_geo)

# The `gyrorts geo` command, compiled in directly so the test needs only the geo library.
gyrorts_add_test(geo_command_tests LABEL unit
  SOURCES geo_command_test.cpp ${PROJECT_SOURCE_DIR}/service/cli/geo_command.cpp
  LIBS gyrorts_geo nlohmann_json::nlohmann_json)

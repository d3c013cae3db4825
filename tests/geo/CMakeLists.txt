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

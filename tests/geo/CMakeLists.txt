# tests/geo: unit tests of the geodetic core.
gyrorts_add_test(geo_tests LABEL unit
  SOURCES angles_test.cpp
  LIBS gyrorts_geo)

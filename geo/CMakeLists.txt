# geo: the pure geodetic and error-model library (angles, CRS via PROJ, reductions, adjustment).
add_library(gyrorts_geo STATIC
  angles.cpp
  crs.cpp
  errc.cpp
  error_model.cpp
  free_station.cpp
  kalman.cpp
  orientation.cpp
  polar.cpp
  reductions.cpp
  statistics.cpp
)
gyrorts_layer_headers(gyrorts_geo geo)
target_link_libraries(gyrorts_geo
  PUBLIC Eigen3::Eigen Boost::boost
  PRIVATE gyrorts_warnings PkgConfig::PROJ)

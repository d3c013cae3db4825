// types.hpp: the plain value types shared by every layer (grid point, polar observation).
#pragma once

namespace gyrorts::geo {

// A point in the mine grid: northing (the paper's x), easting (y), height (z), metres.
struct grid_point {
  double northing = 0.0;
  double easting = 0.0;
  double height = 0.0;
};

// One polar sight as the instrument reports it: hz clockwise circle reading and v zenith angle in
// radians, slope distance in metres.
struct polar_observation {
  double hz = 0.0;
  double v = 0.0;
  double slope = 0.0;
};

}  // namespace gyrorts::geo

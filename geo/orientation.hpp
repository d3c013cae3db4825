// orientation.hpp: grid azimuth from the gyro (Eq. 2), the set-up's orientation omega, gyro
// calibration.
#pragma once

#include "geo/types.hpp"

#include <cstddef>
#include <span>

namespace gyrorts::geo {

// docs/method.md, Eq. 2: alpha_grid = alpha_gyro + gyro_constant - convergence, in [0, 2*pi).
double grid_azimuth(double gyro_azimuth, double gyro_constant, double convergence);

// The orientation unknown omega = alpha_grid - hz (grid azimuth of the circle's zero), in [0,
// 2*pi), from a gyro run whose north-seeking result gyro_azimuth was taken with the telescope at
// hz_at_pointing.
double orientation_from_gyro(double hz_at_pointing, double gyro_azimuth, double gyro_constant,
                             double convergence);

// Grid bearing from one point to another, clockwise from grid north, [0, 2*pi).
double grid_bearing(const grid_point& from, const grid_point& to);

// One gyro run on a surface baseline of known grid coordinates: the gyro on `from`, sighting `to`.
struct baseline_run {
  grid_point from;
  grid_point to;
  double gyro_azimuth = 0.0;  // the gyro's azimuth of the line from -> to, rad
  double convergence = 0.0;   // meridian convergence at `from`, rad
};

// Delta = alpha_grid(known) + gamma - alpha_gyro, in [-pi, pi).
double gyro_constant_from_run(const baseline_run& run);

struct gyro_calibration {
  double gyro_constant = 0.0;  // mean Delta, rad, in [-pi, pi)
  double sigma_mean = 0.0;     // sigma of the mean, rad (0 when runs == 1: unknown)
  double sigma_single = 0.0;  // sigma of one run (n - 1 in the denominator), rad (0 when runs == 1)
  std::size_t runs = 0;
};

// Mean and sigma over one or several runs (differences taken the short way round 0/2*pi).
// Throws std::invalid_argument for an empty span.
gyro_calibration calibrate_gyro_constant(std::span<const baseline_run> runs);

}  // namespace gyrorts::geo

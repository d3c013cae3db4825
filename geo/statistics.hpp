// statistics.hpp: accuracy statistics of the paper (docs/method.md, Eq. 21-24, Tables 2-4).
#pragma once

#include "geo/types.hpp"

#include <Eigen/Core>

#include <span>

namespace gyrorts::geo {

// Eq. 22: 3D distance between a measured point and the ground truth, m.
double error_3d(const grid_point& measured, const grid_point& truth);

// Eq. 21: sqrt(mean(error^2)) over the records of one target. Throws std::invalid_argument if
// empty.
double rmse(std::span<const grid_point> measured, const grid_point& truth);

// Table 2's columns: RMSE per axis and in 3D (total^2 = north^2 + east^2 + height^2), m.
struct axis_rmse {
  double north = 0.0;
  double east = 0.0;
  double height = 0.0;
  double total = 0.0;
};
axis_rmse rmse_per_axis(std::span<const grid_point> measured, const grid_point& truth);

// RMSE divided by the distance from the control point (Table 2).
double relative_rmse(double rmse_value, double distance);

// Eq. 23: horizontal covariance about the truth (not the mean), divided by n, over
// (northing, easting), m^2.
Eigen::Matrix2d covariance_about_truth(std::span<const grid_point> measured,
                                       const grid_point& truth);

// Eq. 24: semi-axes major >= minor (m) and phi, the direction of the major axis measured from
// north towards east, in (-pi/2, pi/2] (phi = atan2(2 Qne, Qnn - Qee) / 2).
struct error_ellipse {
  double major = 0.0;
  double minor = 0.0;
  double phi = 0.0;
};
error_ellipse error_ellipse_of(const Eigen::Matrix2d& covariance);

// Table 4: the gyro error estimate atan(major / distance from the control point), rad.
double gyro_error_estimate(double major, double distance);

}  // namespace gyrorts::geo

// polar.hpp: backsight set-up and polar fix, full covariance (docs/method.md, Eq. 3, 5, 8).
#pragma once

#include "geo/error_model.hpp"
#include "geo/reductions.hpp"
#include "geo/types.hpp"

#include <Eigen/Core>

namespace gyrorts::geo {

// A station set-up: the instrument's mark, its orientation omega (grid azimuth of hz = 0) and
// their joint covariance over (northing, easting, height, omega) in m^2, m*rad, rad^2.
struct station_setup {
  grid_point station;
  double omega = 0.0;
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  double instrument_height = 0.0;
};

// A target position and its 3x3 covariance over (northing, easting, height), m^2.
struct polar_fix {
  grid_point position;
  // Full covariance: set-up (control point, backsight, omega) plus this sight.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  // This sight's part alone: the noise between fixes of one set-up (the set-up's error is common
  // to all of them), the measurement covariance for a Kalman filter run within one set-up.
  Eigen::Matrix3d observation_covariance = Eigen::Matrix3d::Zero();
};

// Station P from a sight to control point A with a known omega (from the gyro, sigma.gyro):
// N_P = N_A - d_a cos(hz + omega), E_P = E_A - d_a sin(hz + omega), H_P = H_A - dh_PA.
// The covariance propagates the control point, the sight (sigma.angle, sigma_distance) and omega to
// first order, keeping the station-omega correlation.
station_setup backsight_setup(const grid_point& control_point, const polar_observation& to_cp,
                              double instrument_height, double reflector_height, double omega,
                              const reduction_params& params, const sigma_model& sigma,
                              const Eigen::Matrix3d& control_point_cov);

// Target T by the polar method (Eq. 8) from a set-up, with the covariance
// J_setup C_setup J_setup^T + J_obs C_obs J_obs^T (so an omega error rotates T about the control
// point). No heap allocation.
polar_fix compute_fix(const station_setup& setup, const polar_observation& obs,
                      double reflector_height, const reduction_params& params,
                      const sigma_model& sigma);

}  // namespace gyrorts::geo

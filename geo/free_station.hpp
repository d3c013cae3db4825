// free_station.hpp: least-squares free station (Gauss-Markov: N, E, H, omega) with a blunder test.
#pragma once

#include "geo/error_model.hpp"
#include "geo/polar.hpp"
#include "geo/reductions.hpp"
#include "geo/types.hpp"

#include <Eigen/Core>

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace gyrorts::geo {

// One sight to a control point of known grid coordinates.
struct control_sight {
  std::string id;
  grid_point control_point;
  Eigen::Matrix3d control_point_cov = Eigen::Matrix3d::Zero();  // (N, E, H), m^2
  polar_observation observation;
  double reflector_height = 0.0;
};

struct free_station_options {
  std::optional<double> gyro_omega;  // omega from a gyro run, weighted with sigma_model::gyro
  double blunder_critical = 3.29;    // |normalised residual| above this flags a sight (99.9 %)
  int max_iterations = 10;
};

// Residuals of one sight (observed minus adjusted) in the reduced observations the adjustment
// uses: hz (rad), grid distance (m), height difference of the marks (m), and their normalised
// residuals (Baarda's w, a-priori sigma0 = 1).
struct sight_residual {
  std::string id;
  double hz = 0.0;
  double distance = 0.0;
  double height = 0.0;
  double w_hz = 0.0;
  double w_distance = 0.0;
  double w_height = 0.0;
  double max_abs_w() const;
};

struct free_station_result {
  station_setup setup;  // station, omega and their 4x4 covariance (control points' included)
  std::vector<sight_residual> residuals;
  std::optional<double> gyro_residual;  // rad, when a gyro omega was used
  double sigma0 = 1.0;                  // a-posteriori sigma of unit weight (1 with no redundancy)
  int degrees_of_freedom = 0;
  std::optional<std::string> suspect;  // id of the control point whose sight fails the test
  bool backsight_only = false;         // true: one control point, solved by backsight_setup
};

// Solves the station from two or more control sights (plus the optional gyro omega), or, with one
// sight and a gyro omega, falls back to backsight_setup. Throws std::invalid_argument when the
// problem has no solution (no sights, one sight without a gyro omega, or a degenerate geometry).
free_station_result solve_free_station(std::span<const control_sight> sights,
                                       double instrument_height, const reduction_params& params,
                                       const sigma_model& sigma,
                                       const free_station_options& options = {});

}  // namespace gyrorts::geo

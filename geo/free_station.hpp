// free_station.hpp: least-squares free station (Gauss-Markov: N, E, H, omega) with a blunder test.
#pragma once

#include "geo/errc.hpp"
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
  double test_probability =
      0.999;  // a sight (or the gyro) fails when its test exceeds this quantile
  int max_iterations = 10;
};

// Residuals of one sight (observed minus adjusted) in the reduced observations the adjustment
// uses: hz (rad), grid distance (m), height difference of the marks (m); their normalised
// residuals (Baarda's w, a-priori sigma0 = 1); and the test of the hypothesis "this control point
// (or this sight) is wrong": T = (Pe)_i^T (P Q_ee P)_ii^+ (Pe)_i over the sight's three reduced
// observations, chi-square with test_dof degrees of freedom when nothing is wrong.
struct sight_residual {
  std::string id;
  double hz = 0.0;
  double distance = 0.0;
  double height = 0.0;
  double w_hz = 0.0;
  double w_distance = 0.0;
  double w_height = 0.0;
  double test = 0.0;
  int test_dof = 0;  // rank of the sight's block (0 when there is no redundancy to test with)
  bool failed = false;
  double max_abs_w() const;
};

struct free_station_result {
  station_setup setup;  // station, omega and their 4x4 covariance (control points' included)
  std::vector<sight_residual> residuals;
  std::optional<double> gyro_residual;  // rad, when a gyro omega was used
  double gyro_w = 0.0;                  // its normalised residual (test w^2, 1 dof)
  double sigma0 = 1.0;                  // a-posteriori sigma of unit weight (1 with no redundancy)
  int degrees_of_freedom = 0;
  // The sight whose test fails by the largest margin (T over its critical value), or "gyro".
  std::optional<std::string> suspect;
  bool backsight_only = false;  // true: one control point, solved by backsight_setup
};

// The quantile of the chi-square distribution with 1, 2 or 3 degrees of freedom.
double chi_square_quantile(double probability, int dof);

// Solves the station from two or more control sights (plus the optional gyro omega), or, with one
// sight and a gyro omega, falls back to backsight_setup. When the problem has no solution the
// result is the reason (geo::errc): no sights, one sight without a gyro omega, a control point at
// the station, control points too close together, or a singular geometry.
result<free_station_result> solve_free_station(std::span<const control_sight> sights,
                                               double instrument_height,
                                               const reduction_params& params,
                                               const sigma_model& sigma,
                                               const free_station_options& options = {});

}  // namespace gyrorts::geo

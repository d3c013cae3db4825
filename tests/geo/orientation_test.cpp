// orientation_test.cpp: Eq. 2, omega from a gyro run and the calibration of the gyro constant.
#include "geo/orientation.hpp"
#include "geo/angles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace gyrorts::geo {
namespace {

TEST(Orientation, Eq2GridAzimuth) {
  // 45 deg + 120" - 0.3 deg = 44.7333... deg.
  const double alpha = grid_azimuth(deg_to_rad(45.0), arcsec_to_rad(120.0), deg_to_rad(0.3));
  EXPECT_NEAR(rad_to_deg(alpha), 45.0 + 120.0 / 3600.0 - 0.3, 1e-12);
  // Wraps into [0, 2*pi): 359.99 deg + 0.02 deg = 0.01 deg; 0.1 deg - 0.3 deg = 359.8 deg.
  EXPECT_NEAR(rad_to_deg(grid_azimuth(deg_to_rad(359.99), deg_to_rad(0.02), 0.0)), 0.01, 1e-9);
  EXPECT_NEAR(rad_to_deg(grid_azimuth(deg_to_rad(0.1), 0.0, deg_to_rad(0.3))), 359.8, 1e-9);
}

TEST(Orientation, OmegaIsGridAzimuthMinusHz) {
  // The telescope at hz = 10 deg pointed at grid azimuth 44.7333 deg: omega = 34.7333 deg, and
  // any later reading hz has grid azimuth hz + omega.
  const double omega = orientation_from_gyro(deg_to_rad(10.0), deg_to_rad(45.0),
                                             arcsec_to_rad(120.0), deg_to_rad(0.3));
  EXPECT_NEAR(rad_to_deg(omega), 34.7 + 120.0 / 3600.0, 1e-12);
  const double wrapped = orientation_from_gyro(deg_to_rad(350.0), deg_to_rad(5.0), 0.0, 0.0);
  EXPECT_NEAR(rad_to_deg(wrapped), 15.0, 1e-9);
}

TEST(Orientation, GridBearing) {
  EXPECT_NEAR(grid_bearing({0, 0, 0}, {0, 10, 0}), pi / 2.0, 1e-15);
  EXPECT_NEAR(grid_bearing({0, 0, 0}, {-10, -10, 0}), 1.25 * pi, 1e-15);
  EXPECT_NEAR(grid_bearing({5, 5, 0}, {6, 5 - 1e-12, 0}), two_pi - 1e-12, 1e-15);
}

// Runs on a baseline whose grid bearing is just below 360 deg, so the gyro readings straddle 0.
std::vector<baseline_run> runs_with_errors(double delta, double gamma,
                                           const std::vector<double>& errors_arcsec) {
  const grid_point from{3000000.0, 500000.0, 10.0};
  const grid_point to{3000500.0, 499999.95, 12.0};  // bearing 360 deg - 20.6"
  std::vector<baseline_run> runs;
  for (double e : errors_arcsec) {
    // alpha_gyro = alpha_grid + gamma - delta, observed with error e.
    const double gyro = normalize_2pi(grid_bearing(from, to) + gamma - delta + arcsec_to_rad(e));
    runs.push_back({from, to, gyro, gamma});
  }
  return runs;
}

TEST(Orientation, GyroConstantFromOneRun) {
  const double delta = arcsec_to_rad(37.5);
  const double gamma = arcsec_to_rad(-412.3);
  const auto runs = runs_with_errors(delta, gamma, {0.0});
  EXPECT_NEAR(gyro_constant_from_run(runs[0]), delta, 1e-12);
  const gyro_calibration c = calibrate_gyro_constant(runs);
  EXPECT_EQ(c.runs, 1u);
  EXPECT_NEAR(c.gyro_constant, delta, 1e-12);
  EXPECT_EQ(c.sigma_single, 0.0);
}

TEST(Orientation, CalibrationMeanAndSigmaOverSeveralRuns) {
  const double delta = arcsec_to_rad(-15.0);  // negative: the estimates straddle 0 too
  const double gamma = arcsec_to_rad(20.0);
  const std::vector<double> errors{12.0, -30.0, 8.5, -4.0, 21.0, -2.5};
  const gyro_calibration c = calibrate_gyro_constant(runs_with_errors(delta, gamma, errors));
  // Delta_i = delta - e_i, so the mean is delta - mean(e) and sigma is the sample sigma of e.
  const double n = static_cast<double>(errors.size());
  const double mean_e = std::accumulate(errors.begin(), errors.end(), 0.0) / n;
  double ss = 0.0;
  for (double e : errors) ss += (e - mean_e) * (e - mean_e);
  const double sigma_e = std::sqrt(ss / (n - 1.0));
  EXPECT_EQ(c.runs, errors.size());
  EXPECT_NEAR(rad_to_arcsec(c.gyro_constant), -15.0 - mean_e, 1e-6);
  EXPECT_NEAR(rad_to_arcsec(c.sigma_single), sigma_e, 1e-6);
  EXPECT_NEAR(rad_to_arcsec(c.sigma_mean), sigma_e / std::sqrt(n), 1e-6);
}

TEST(Orientation, CalibrationNeedsARun) {
  EXPECT_THROW((void)calibrate_gyro_constant({}), std::invalid_argument);
}

}  // namespace
}  // namespace gyrorts::geo

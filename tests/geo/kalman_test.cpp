// kalman_test.cpp: the constant-velocity filter: tracking at 0.2 m/s from 3 Hz fixes, velocity
// convergence, the innovation gate and the re-pointing direction.
#include "geo/kalman.hpp"
#include "tests/geo/paper_geometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>

namespace gyrorts::geo {
namespace {

// Chi-square CDF with 3 degrees of freedom: P(3/2, x/2) = erf(sqrt(x/2)) - sqrt(2x/pi) e^(-x/2).
double chi2_3_cdf(double x) {
  return std::erf(std::sqrt(x / 2.0)) - std::sqrt(2.0 * x / pi) * std::exp(-x / 2.0);
}

TEST(Kalman, GateIsTheChiSquare999Quantile) {
  EXPECT_NEAR(chi2_3_cdf(chi2_3dof_999), 0.999, 1e-12);
  EXPECT_EQ(kalman_params{}.gate, chi2_3dof_999);
}

struct track {
  grid_point start{3850200.0, 520700.0, -309.0};
  Eigen::Vector3d velocity{0.2 * std::cos(deg_to_rad(30.0)), 0.2 * std::sin(deg_to_rad(30.0)),
                           0.002};
  grid_point at(double t) const {
    return {start.northing + velocity.x() * t, start.easting + velocity.y() * t,
            start.height + velocity.z() * t};
  }
};

Eigen::Matrix3d measurement_covariance() {
  Eigen::Matrix3d r;  // 2-3 mm, correlated as a polar fix is
  r << 6e-6, 2e-6, 0.0, 2e-6, 4e-6, 0.0, 0.0, 0.0, 1e-6;
  return r;
}

TEST(Kalman, TracksAtTwentyCentimetresPerSecondAndRejectsAnOutlier) {
  // The shearer hauls at 0.2 m/s with small changes of speed: piecewise constant accelerations of
  // sigma 0.002 m/s^2, the filter's own model, so that the filter should be consistent.
  const double accel_sigma = 0.002;
  const double dt = 1.0 / 3.0;
  const Eigen::Matrix3d r = measurement_covariance();
  const Eigen::Matrix3d l = r.llt().matrixL();
  std::mt19937_64 rng(17);
  std::normal_distribution<double> unit(0.0, 1.0);
  kalman_params params;
  params.process_noise = accel_sigma;
  cv_kalman filter(params);
  Eigen::Vector3d position(3850200.0, 520700.0, -309.0);
  Eigen::Vector3d velocity(0.2 * std::cos(deg_to_rad(30.0)), 0.2 * std::sin(deg_to_rad(30.0)), 0.0);
  double nis_sum = 0.0;
  int nis_count = 0;
  double raw_squares = 0.0;
  double smoothed_squares = 0.0;
  int compared = 0;
  int false_alarms = 0;
  const int fixes = 3 * 300;  // five minutes at 3 Hz
  for (int k = 0; k < fixes; ++k) {
    const double t = k * dt;
    if (k > 0) {
      const Eigen::Vector3d a = accel_sigma * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      position += velocity * dt + 0.5 * a * dt * dt;
      velocity += a * dt;
    }
    const Eigen::Vector3d noisy = position + l * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const grid_point z{noisy.x(), noisy.y(), noisy.z()};
    if (k == 450) {
      // A 10-sigma outlier (the prism of the wrong target, say) along the first axis.
      grid_point outlier = z;
      outlier.northing += 10.0 * std::sqrt(r(0, 0) + filter.state_at(t).covariance(0, 0));
      const kalman_state before = filter.state_at(t);
      const update_result u = filter.update(t, outlier, r);
      EXPECT_FALSE(u.accepted);
      EXPECT_GT(u.nis, params.gate);
      EXPECT_NEAR(filter.state().position.northing, before.position.northing, 1e-9);
      continue;
    }
    const update_result u = filter.update(t, z, r);
    if (!u.accepted) {
      ++false_alarms;
      continue;
    }
    if (k > 60) {
      nis_sum += u.nis;
      ++nis_count;
      const kalman_state& s = filter.state();
      smoothed_squares +=
          (Eigen::Vector3d(s.position.northing, s.position.easting, s.position.height) - position)
              .squaredNorm();
      raw_squares += (noisy - position).squaredNorm();
      ++compared;
      // The velocity has converged: within 4 of its own sigmas, and within 1 cm/s.
      if (k > 300) {
        const Eigen::Vector3d ev = s.velocity - velocity;
        const Eigen::Matrix3d pv = s.covariance.bottomRightCorner<3, 3>();
        EXPECT_LT(ev.dot(pv.llt().solve(ev)), 4.0 * 4.0 * 3.0) << "fix " << k;
        EXPECT_LT(ev.norm(), 0.01) << "fix " << k;
      }
    }
  }
  // A 99.9 % gate rejects one good fix in a thousand: 0.9 expected here, more than 5 is
  // improbable (Poisson, p < 1e-3).
  EXPECT_LE(false_alarms, 5);
  // Consistent: the mean NIS is the number of degrees of freedom, 3 (sampling sigma ~0.1).
  EXPECT_NEAR(nis_sum / nis_count, 3.0, 0.4);
  // The smoothed track is better than the raw fixes.
  EXPECT_LT(std::sqrt(smoothed_squares / compared), 0.7 * std::sqrt(raw_squares / compared));
}

TEST(Kalman, PredictionAndRepointingAtALostPrism) {
  const track truth;
  const Eigen::Matrix3d r = measurement_covariance() * 1e-4;  // nearly exact fixes
  cv_kalman filter;
  for (int k = 0; k < 60; ++k) filter.update(k / 3.0, truth.at(k / 3.0), r);
  const double t_lost = 59.0 / 3.0 + 4.0;  // four seconds without a fix
  const kalman_state s = filter.state_at(t_lost);
  const grid_point expected = truth.at(t_lost);
  EXPECT_NEAR(s.position.northing, expected.northing, 1e-3);
  EXPECT_NEAR(s.position.easting, expected.easting, 1e-3);
  // Re-pointing: the direction the station would read to the predicted position.
  const test::paper_layout g;
  station_setup setup;
  setup.station = g.station;
  setup.omega = g.omega;
  setup.instrument_height = 1.2;
  const pointing aim = filter.predicted_direction(setup, t_lost, 0.3, g.params);
  const polar_observation want = test::observe(g.station, g.omega, 1.2, expected, 0.3, g.params);
  const double d =
      std::hypot(expected.northing - g.station.northing, expected.easting - g.station.easting);
  EXPECT_LT(std::abs(angle_difference(aim.hz, want.hz)) * d, 1e-3);
  EXPECT_LT(std::abs(aim.v - want.v) * d, 1e-3);
  EXPECT_NEAR(aim.slope, want.slope, 1e-3);
  // state_at does not move the filter.
  EXPECT_LT(filter.state().t, t_lost);
}

TEST(Kalman, RestartsAfterTooManyRejectionsInARow) {
  cv_kalman filter;
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 1e-6;
  for (int k = 0; k < 10; ++k) filter.update(k, {0.0, 0.0, 0.0}, r);
  // The target really is somewhere else now (the support advanced): after the configured number
  // of rejections the filter starts again on the new position.
  const int limit = kalman_params{}.max_consecutive_rejections;
  for (int k = 0; k < limit; ++k) EXPECT_FALSE(filter.update(10 + k, {5.0, 0.0, 0.0}, r).accepted);
  EXPECT_TRUE(filter.update(10 + limit, {5.0, 0.0, 0.0}, r).accepted);
  EXPECT_DOUBLE_EQ(filter.state().position.northing, 5.0);
}

}  // namespace
}  // namespace gyrorts::geo

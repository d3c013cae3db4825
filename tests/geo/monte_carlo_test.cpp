// monte_carlo_test.cpp: simulated fixes of the paper's geometry against the propagated covariance,
// and the size and direction of Eq. 11's error (the gyro term counted twice as if independent).
#include "geo/error_model.hpp"
#include "geo/polar.hpp"
#include "tests/geo/paper_geometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>

namespace gyrorts::geo {
namespace {

using test::paper_layout;

// 40 000 draws: the sampling sigma of a variance ratio is sqrt(2/n) = 0.7 %, so 3 % is 4 sigma.
constexpr int full_draws = 40000;
// The Eq. 11 tests compare gaps of 20-30 % in variance: 10 000 draws suffice.
constexpr int quick_draws = 10000;

struct simulation {
  std::array<Eigen::Matrix3d, 4> sample;      // about the truth, divided by n
  std::array<Eigen::Matrix3d, 4> propagated;  // compute_fix at the noise-free observations
};

simulation simulate(const paper_layout& g, const sigma_model& sigma, std::uint64_t seed,
                    int draws) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::Matrix3d cp_cov = sigma.control_point_covariance();
  const polar_observation to_a = test::observe(g.station, g.omega, 0.0, g.bs1, 0.0, g.params);
  std::array<polar_observation, 4> to_t;
  for (std::size_t i = 0; i < 4; ++i) {
    to_t[i] = test::observe(g.station, g.omega, 0.0, g.targets[i], 0.0, g.params);
  }
  simulation out;
  const station_setup exact =
      backsight_setup(g.bs1, to_a, 0.0, 0.0, g.omega, g.params, sigma, cp_cov);
  for (std::size_t i = 0; i < 4; ++i) {
    out.propagated[i] = compute_fix(exact, to_t[i], 0.0, g.params, sigma).covariance;
    out.sample[i].setZero();
  }
  const auto noisy = [&](const polar_observation& o) {
    return polar_observation{o.hz + sigma.angle * unit(rng), o.v + sigma.angle * unit(rng),
                             o.slope + sigma.sigma_distance(o.slope) * unit(rng)};
  };
  for (int k = 0; k < draws; ++k) {
    const grid_point a{g.bs1.northing + std::sqrt(cp_cov(0, 0)) * unit(rng),
                       g.bs1.easting + std::sqrt(cp_cov(1, 1)) * unit(rng),
                       g.bs1.height + std::sqrt(cp_cov(2, 2)) * unit(rng)};
    const double omega = g.omega + sigma.gyro * unit(rng);
    const station_setup s =
        backsight_setup(a, noisy(to_a), 0.0, 0.0, omega, g.params, sigma, cp_cov);
    for (std::size_t i = 0; i < 4; ++i) {
      const polar_fix f = compute_fix(s, noisy(to_t[i]), 0.0, g.params, sigma);
      const Eigen::Vector3d e(f.position.northing - g.targets[i].northing,
                              f.position.easting - g.targets[i].easting,
                              f.position.height - g.targets[i].height);
      out.sample[i] += e * e.transpose() / static_cast<double>(draws);
    }
  }
  return out;
}

sigma_model paper_sigma() {
  sigma_model sigma;  // Table 1: 0.5", 0.6 mm + 1 ppm, gyro 90"
  sigma.control_point_horizontal = 0.001;
  sigma.control_point_height = 0.001;
  return sigma;
}

TEST(MonteCarlo, PropagatedCovarianceMatchesSimulatedFixes) {
  const paper_layout g;
  const simulation sim = simulate(g, paper_sigma(), 20240601, full_draws);
  for (std::size_t i = 0; i < 4; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      const double ratio = sim.sample[i](axis, axis) / sim.propagated[i](axis, axis);
      EXPECT_NEAR(ratio, 1.0, 0.03) << "target " << i << " axis " << axis;
    }
    // The north-east correlation, which carries the rotation about BS1, agrees as well.
    const auto corr = [](const Eigen::Matrix3d& c) {
      return c(0, 1) / std::sqrt(c(0, 0) * c(1, 1));
    };
    EXPECT_NEAR(corr(sim.sample[i]), corr(sim.propagated[i]), 0.02) << "target " << i;
  }
}

// Eq. 11's horizontal variance with the paper's inputs (theta = pi/2 - v, sigma_d from Eq. 7/10).
double eq11_horizontal_variance(const paper_layout& g, const sigma_model& sigma,
                                const grid_point& t) {
  const polar_observation to_a = test::observe(g.station, g.omega, 0.0, g.bs1, 0.0, g.params);
  const polar_observation to_t = test::observe(g.station, g.omega, 0.0, t, 0.0, g.params);
  const double theta_1 = pi / 2.0 - to_a.v;
  const double theta_2 = pi / 2.0 - to_t.v;
  const double d_a = horizontal_distance(to_a.slope, to_a.v);
  const double d_t = horizontal_distance(to_t.slope, to_t.v);
  const double sd_a =
      eq7_sigma_d(sigma.sigma_distance(to_a.slope), sigma.angle, to_a.slope, theta_1);
  const double sd_t =
      eq10_sigma_d(sigma.sigma_distance(to_t.slope), sigma.angle, to_t.slope, theta_2);
  const horizontal_sigma cp{sigma.control_point_horizontal, sigma.control_point_horizontal};
  const horizontal_sigma h = eq11_target_sigma(cp, d_a, to_a.hz + g.omega, sd_a, d_t,
                                               to_t.hz + g.omega, sd_t, sigma.angle, sigma.gyro);
  return h.total() * h.total();
}

TEST(MonteCarlo, Eq11MisstatesTheGyroTermByTheRotationAboutBs1) {
  const paper_layout g;
  const sigma_model sigma = paper_sigma();
  const simulation sim = simulate(g, sigma, 777, quick_draws);
  for (std::size_t i = 0; i < 4; ++i) {
    const grid_point& t = g.targets[i];
    const double d_a =
        std::hypot(g.bs1.northing - g.station.northing, g.bs1.easting - g.station.easting);
    const double d_t = std::hypot(t.northing - g.station.northing, t.easting - g.station.easting);
    const double at = std::hypot(t.northing - g.bs1.northing, t.easting - g.bs1.easting);
    const double product = sim.propagated[i].topLeftCorner<2, 2>().trace();
    const double simulated = sim.sample[i].topLeftCorner<2, 2>().trace();
    const double eq11 = eq11_horizontal_variance(g, sigma, t);
    // docs/method.md, "The orientation error rotates the target about the control point": Eq. 11
    // has (d_a^2 + d_t^2) sigma^2 where the truth is |AT|^2 sigma^2. Here the station is between
    // BS1 and the targets, |AT| > sqrt(d_a^2 + d_t^2): Eq. 11 is too small.
    const double predicted_gap = (at * at - d_a * d_a - d_t * d_t) * sigma.gyro * sigma.gyro;
    ASSERT_GT(predicted_gap, 0.0);
    EXPECT_LT(eq11, product);
    EXPECT_LT(eq11, simulated * (1.0 - 4.0 * std::sqrt(2.0 / quick_draws)));  // beyond sampling
    // The other terms agree to a few 1e-4 (grid factor, curvature), so the gap is the gyro term.
    EXPECT_NEAR(product - eq11, predicted_gap, 0.01 * predicted_gap) << "target " << i;
    // And the product's horizontal sigma is the rotation about BS1 up to the RTS's own terms.
    EXPECT_NEAR(std::sqrt(product), at * sigma.gyro, 0.02 * at * sigma.gyro);
    RecordProperty("eq11_to_product_sigma_" + std::to_string(i),
                   std::to_string(std::sqrt(eq11 / product)));
  }
}

TEST(MonteCarlo, Eq11OverstatesWhenTargetAndControlPointAreOnOneSide) {
  // Station off to the side, BS1 and the targets in similar directions: |AT| < sqrt(da^2 + dt^2).
  paper_layout g;
  g.station = test::offset(g.bs1, 180.0, 40.0, 0.5);
  const sigma_model sigma = paper_sigma();
  const simulation sim = simulate(g, sigma, 4242, quick_draws);
  for (std::size_t i = 0; i < 4; ++i) {
    const grid_point& t = g.targets[i];
    const double d_a =
        std::hypot(g.bs1.northing - g.station.northing, g.bs1.easting - g.station.easting);
    const double d_t = std::hypot(t.northing - g.station.northing, t.easting - g.station.easting);
    const double at = std::hypot(t.northing - g.bs1.northing, t.easting - g.bs1.easting);
    const double predicted_gap = (d_a * d_a + d_t * d_t - at * at) * sigma.gyro * sigma.gyro;
    ASSERT_GT(predicted_gap, 0.0);
    const double product = sim.propagated[i].topLeftCorner<2, 2>().trace();
    const double simulated = sim.sample[i].topLeftCorner<2, 2>().trace();
    const double eq11 = eq11_horizontal_variance(g, sigma, t);
    EXPECT_GT(eq11, simulated * (1.0 + 4.0 * std::sqrt(2.0 / quick_draws)));
    EXPECT_NEAR(eq11 - product, predicted_gap, 0.01 * predicted_gap) << "target " << i;
    // Four sampling sigmas of a variance ratio from quick_draws draws.
    EXPECT_NEAR(simulated / product, 1.0, 4.0 * std::sqrt(2.0 / quick_draws));
    RecordProperty("eq11_to_product_sigma_" + std::to_string(i),
                   std::to_string(std::sqrt(eq11 / product)));
  }
}

}  // namespace
}  // namespace gyrorts::geo

// free_station_test.cpp: the Gauss-Markov free station: exact recovery, blunder test, fallback, and
// its covariance against a Monte Carlo.
#include "geo/free_station.hpp"
#include "geo/kalman.hpp"
#include "tests/geo/paper_geometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>
#include <stdexcept>
#include <vector>

namespace gyrorts::geo {
namespace {

struct layout {
  grid_point station{3850100.0, 520700.0, -310.0};
  double omega = deg_to_rad(211.75);
  double instrument_height = 0.0;
  reduction_params params{0.13, 6371000.0, -310.0, 1.000112};
  std::vector<control_sight> sights;

  layout() {
    const double bearings[] = {12.0, 131.0, 247.0};
    const double distances[] = {35.0, 48.0, 62.0};
    const double heights[] = {1.2, -0.7, 2.1};
    const char* ids[] = {"CP1", "CP2", "CP3"};
    for (int i = 0; i < 3; ++i) {
      control_sight s;
      s.id = ids[i];
      s.control_point = test::offset(station, bearings[i], distances[i], heights[i]);
      s.reflector_height = 0.1 * i;
      s.observation = test::observe(station, omega, instrument_height, s.control_point,
                                    s.reflector_height, params);
      sights.push_back(s);
    }
  }
};

TEST(FreeStation, RecoversTheStationFromNoiseFreeData) {
  const layout g;
  const sigma_model sigma;
  for (const bool with_gyro : {false, true}) {
    for (const std::size_t n : {std::size_t{2}, std::size_t{3}}) {
      free_station_options options;
      if (with_gyro) options.gyro_omega = g.omega;
      const free_station_result r =
          solve_free_station(std::span(g.sights).first(n), g.instrument_height, g.params, sigma,
                             options)
              .value();
      EXPECT_LT(std::abs(r.setup.station.northing - g.station.northing), 1e-4);
      EXPECT_LT(std::abs(r.setup.station.easting - g.station.easting), 1e-4);
      EXPECT_LT(std::abs(r.setup.station.height - g.station.height), 1e-4);
      EXPECT_LT(std::abs(angle_difference(r.setup.omega, g.omega)), arcsec_to_rad(0.001));
      EXPECT_EQ(r.degrees_of_freedom, static_cast<int>(3 * n + (with_gyro ? 1 : 0)) - 4);
      EXPECT_FALSE(r.suspect.has_value());
      EXPECT_EQ(r.residuals.size(), n);
      for (const sight_residual& s : r.residuals) EXPECT_FALSE(s.failed) << s.id;
      EXPECT_FALSE(r.backsight_only);
    }
  }
}

TEST(FreeStation, FlagsAControlPointShiftedBy5cm) {
  const sigma_model sigma;
  for (std::size_t bad = 0; bad < 3; ++bad) {
    for (const double direction : {0.0, 90.0, 200.0}) {
      layout g;
      // The control point's coordinates are wrong by 5 cm; the instrument saw the true mark.
      const grid_point wrong = test::offset(g.sights[bad].control_point, direction, 0.05, 0.0);
      g.sights[bad].control_point = wrong;
      free_station_options options;
      options.gyro_omega = g.omega;
      const free_station_result r =
          solve_free_station(g.sights, g.instrument_height, g.params, sigma, options).value();
      ASSERT_TRUE(r.suspect.has_value()) << bad << " " << direction;
      EXPECT_EQ(*r.suspect, g.sights[bad].id) << "shift towards " << direction;
      EXPECT_TRUE(r.residuals[bad].failed);
      EXPECT_GT(r.residuals[bad].test, chi_square_quantile(0.999, r.residuals[bad].test_dof));
      EXPECT_GT(r.sigma0, 10.0);
    }
  }
}

TEST(FreeStation, ChiSquareQuantiles) {
  // Closed forms: chi2(1) = z^2 with z = 3.2905267 (two-sided 99.9 % normal), chi2(2) = -2 ln(a).
  EXPECT_NEAR(chi_square_quantile(0.999, 1), 3.2905267314919255 * 3.2905267314919255, 1e-9);
  EXPECT_NEAR(chi_square_quantile(0.999, 2), -2.0 * std::log(0.001), 1e-9);
  EXPECT_NEAR(chi_square_quantile(0.95, 2), -2.0 * std::log(0.05), 1e-9);
  EXPECT_NEAR(chi_square_quantile(0.999, 3), chi2_3dof_999, 1e-9);
  EXPECT_THROW((void)chi_square_quantile(0.999, 4), std::invalid_argument);
}

TEST(FreeStation, OneControlPointFallsBackToTheBacksight) {
  const layout g;
  const sigma_model sigma;
  free_station_options options;
  options.gyro_omega = g.omega;
  const auto one = std::span(g.sights).first(1);
  const free_station_result r = solve_free_station(one, 0.0, g.params, sigma, options).value();
  EXPECT_TRUE(r.backsight_only);
  EXPECT_EQ(r.degrees_of_freedom, 0);
  const station_setup b =
      backsight_setup(one[0].control_point, one[0].observation, 0.0, one[0].reflector_height,
                      g.omega, g.params, sigma, one[0].control_point_cov);
  EXPECT_EQ(r.setup.station.northing, b.station.northing);
  EXPECT_EQ(r.setup.covariance, b.covariance);
  EXPECT_EQ(solve_free_station(one, 0.0, g.params, sigma, {}).error(), errc::needs_gyro_omega);
  EXPECT_EQ(solve_free_station({}, 0.0, g.params, sigma, options).error(), errc::no_sights);
}

// Sights that do not determine a station are refused with the reason, never thrown: two sights to
// one and the same point (two ids, one mark), and a control point where the station stands.
TEST(FreeStation, DegenerateSightsAreRefusedWithTheReason) {
  const layout g;
  const sigma_model sigma;
  std::vector<control_sight> same = {g.sights[0], g.sights[0]};
  same[1].id = "twin";
  const auto twins = solve_free_station(same, 0.0, g.params, sigma, {});
  ASSERT_FALSE(twins);
  EXPECT_EQ(twins.error(), errc::points_too_close);
  EXPECT_EQ(&twins.error().category(), &geo_category());
  EXPECT_FALSE(twins.error().message().empty());

  // A second sight of zero length: the control point is the station's own mark. With the gyro the
  // start values are good, and the model meets the point at the station.
  std::vector<control_sight> at_station = {g.sights[0], g.sights[1]};
  at_station[1].control_point = g.station;
  at_station[1].observation.slope = 0.0;
  free_station_options options;
  options.gyro_omega = g.omega;
  const auto zero = solve_free_station(at_station, g.instrument_height, g.params, sigma, options);
  ASSERT_FALSE(zero);
  EXPECT_TRUE(zero.error() == errc::control_point_at_station ||
              zero.error() == errc::points_too_close)
      << zero.error().message();
}

TEST(FreeStation, CovarianceAndSigma0AgreeWithMonteCarlo) {
  const layout g;
  sigma_model sigma;
  sigma.control_point_horizontal = 0.001;
  sigma.control_point_height = 0.0015;
  std::mt19937_64 rng(99);
  std::normal_distribution<double> unit(0.0, 1.0);
  constexpr int draws = 5000;
  Eigen::Matrix4d sample = Eigen::Matrix4d::Zero();
  double sigma0_squares = 0.0;
  Eigen::Matrix4d propagated;
  int dof = 0;
  for (int k = 0; k < draws; ++k) {
    std::vector<control_sight> noisy = g.sights;
    for (control_sight& s : noisy) {
      s.control_point_cov = sigma.control_point_covariance();
      s.control_point.northing += sigma.control_point_horizontal * unit(rng);
      s.control_point.easting += sigma.control_point_horizontal * unit(rng);
      s.control_point.height += sigma.control_point_height * unit(rng);
      s.observation.hz += sigma.angle * unit(rng);
      s.observation.v += sigma.angle * unit(rng);
      s.observation.slope += sigma.sigma_distance(s.observation.slope) * unit(rng);
    }
    free_station_options options;
    options.gyro_omega = g.omega + sigma.gyro * unit(rng);
    const free_station_result r = solve_free_station(noisy, 0.0, g.params, sigma, options).value();
    const Eigen::Vector4d e(
        r.setup.station.northing - g.station.northing, r.setup.station.easting - g.station.easting,
        r.setup.station.height - g.station.height, angle_difference(r.setup.omega, g.omega));
    sample += e * e.transpose() / draws;
    sigma0_squares += r.sigma0 * r.sigma0 / draws;
    propagated = r.setup.covariance;
    dof = r.degrees_of_freedom;
  }
  // Sigma ratios: sampling sigma 1/sqrt(2n) = 1 %; allow 4 of them.
  const double tolerance = 4.0 / std::sqrt(2.0 * draws);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::sqrt(sample(i, i) / propagated(i, i)), 1.0, tolerance) << "unknown " << i;
  }
  // E[sigma0^2] = 1, with sampling sigma sqrt(2 / dof / n).
  EXPECT_NEAR(sigma0_squares, 1.0, 4.0 * std::sqrt(2.0 / dof / draws));
}

}  // namespace
}  // namespace gyrorts::geo

// polar_test.cpp: backsight set-up and polar fix: closure, Jacobians against numerical derivatives.
#include "geo/polar.hpp"
#include "tests/geo/paper_geometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace gyrorts::geo {
namespace {

using test::paper_layout;

TEST(Polar, NoiseFreeChainReproducesTheMarks) {
  const paper_layout g;
  const sigma_model sigma;
  const polar_observation to_a = test::observe(g.station, g.omega, 1.62, g.bs1, 0.21, g.params);
  const station_setup setup =
      backsight_setup(g.bs1, to_a, 1.62, 0.21, g.omega, g.params, sigma, Eigen::Matrix3d::Zero());
  EXPECT_NEAR(setup.station.northing, g.station.northing, 1e-9);
  EXPECT_NEAR(setup.station.easting, g.station.easting, 1e-9);
  EXPECT_NEAR(setup.station.height, g.station.height, 1e-9);
  for (const grid_point& t : g.targets) {
    const polar_observation obs = test::observe(g.station, g.omega, 1.62, t, 0.15, g.params);
    const polar_fix fix = compute_fix(setup, obs, 0.15, g.params, sigma);
    EXPECT_NEAR(fix.position.northing, t.northing, 1e-9);
    EXPECT_NEAR(fix.position.easting, t.easting, 1e-9);
    EXPECT_NEAR(fix.position.height, t.height, 1e-9);
  }
}

TEST(Polar, Eq5And8SignsOnASimpleLine) {
  // A due east of the station at 100 m, level, omega 0, grid factor 1: P = A - (0, 100).
  reduction_params params;
  params.refraction_k = 1.0;  // no curvature term: plain Eq. 3
  const grid_point a{1000.0, 2100.0, 50.0};
  const polar_observation to_a{pi / 2.0, pi / 2.0, 100.0};
  const station_setup s =
      backsight_setup(a, to_a, 0.0, 0.0, 0.0, params, sigma_model{}, Eigen::Matrix3d::Zero());
  EXPECT_NEAR(s.station.northing, 1000.0, 1e-9);
  EXPECT_NEAR(s.station.easting, 2000.0, 1e-9);
  EXPECT_NEAR(s.station.height, 50.0, 1e-9);
  // Target due north, 10 m, looking up at 45 degrees: dh = +10 m.
  const polar_fix f =
      compute_fix(s, {0.0, pi / 4.0, 10.0 * std::sqrt(2.0)}, 0.0, params, sigma_model{});
  EXPECT_NEAR(f.position.northing, 1010.0, 1e-9);
  EXPECT_NEAR(f.position.easting, 2000.0, 1e-9);
  EXPECT_NEAR(f.position.height, 60.0, 1e-9);
}

// Position of the target as a function of every input (A, backsight obs, omega, foresight obs).
using inputs = Eigen::Matrix<double, 10, 1>;
Eigen::Vector3d chain(const inputs& x, const reduction_params& params) {
  const station_setup s = backsight_setup({x(0), x(1), x(2)}, {x(3), x(4), x(5)}, 1.5, 0.2, x(6),
                                          params, sigma_model{}, Eigen::Matrix3d::Zero());
  const polar_fix f = compute_fix(s, {x(7), x(8), x(9)}, 0.1, params, sigma_model{});
  return {f.position.northing, f.position.easting, f.position.height};
}

TEST(Polar, CovarianceEqualsNumericalJacobianPropagation) {
  const paper_layout g;
  sigma_model sigma;
  sigma.control_point_horizontal = 0.002;
  sigma.control_point_height = 0.003;
  const polar_observation to_a = test::observe(g.station, g.omega, 1.5, g.bs1, 0.2, g.params);
  const polar_observation to_t =
      test::observe(g.station, g.omega, 1.5, g.targets[3], 0.1, g.params);
  inputs x;
  x << g.bs1.northing, g.bs1.easting, g.bs1.height, to_a.hz, to_a.v, to_a.slope, g.omega, to_t.hz,
      to_t.v, to_t.slope;

  // Central differences of the whole chain.
  Eigen::Matrix<double, 3, 10> j;
  for (int i = 0; i < 10; ++i) {
    const double h = i < 3 || i == 5 || i == 9 ? 1e-3 : 1e-6;
    inputs plus = x;
    inputs minus = x;
    plus(i) += h;
    minus(i) -= h;
    j.col(i) = (chain(plus, g.params) - chain(minus, g.params)) / (2.0 * h);
  }
  Eigen::Matrix<double, 10, 10> c = Eigen::Matrix<double, 10, 10>::Zero();
  c.topLeftCorner<3, 3>() = sigma.control_point_covariance();
  const double sa2 = sigma.angle * sigma.angle;
  c(3, 3) = c(4, 4) = c(7, 7) = c(8, 8) = sa2;
  c(5, 5) = std::pow(sigma.sigma_distance(to_a.slope), 2);
  c(9, 9) = std::pow(sigma.sigma_distance(to_t.slope), 2);
  c(6, 6) = sigma.gyro * sigma.gyro;
  const Eigen::Matrix3d expected = j * c * j.transpose();

  const station_setup s = backsight_setup(g.bs1, to_a, 1.5, 0.2, g.omega, g.params, sigma,
                                          sigma.control_point_covariance());
  const polar_fix f = compute_fix(s, to_t, 0.1, g.params, sigma);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(f.covariance(r, k), expected(r, k), 1e-6 * expected.norm()) << r << "," << k;
    }
  }
  // The observation part alone is the foresight's contribution.
  const Eigen::Matrix3d fore =
      j.rightCols<3>() * c.bottomRightCorner<3, 3>() * j.rightCols<3>().transpose();
  EXPECT_LT((f.observation_covariance - fore).norm(), 1e-6 * fore.norm());
}

TEST(Polar, OmegaErrorRotatesTheTargetAboutTheControlPoint) {
  // With only the gyro uncertain, the horizontal sigma is |AT| * sigma_omega, perpendicular to AT.
  const paper_layout g;
  sigma_model sigma;
  sigma.angle = 0.0;
  sigma.distance_a = 0.0;
  sigma.distance_b_ppm = 0.0;
  const polar_observation to_a = test::observe(g.station, g.omega, 0.0, g.bs1, 0.0, g.params);
  const station_setup s =
      backsight_setup(g.bs1, to_a, 0.0, 0.0, g.omega, g.params, sigma, Eigen::Matrix3d::Zero());
  for (const grid_point& t : g.targets) {
    const polar_fix f = compute_fix(s, test::observe(g.station, g.omega, 0.0, t, 0.0, g.params),
                                    0.0, g.params, sigma);
    const Eigen::Vector2d at(t.northing - g.bs1.northing, t.easting - g.bs1.easting);
    const Eigen::Matrix2d h = f.covariance.topLeftCorner<2, 2>();
    EXPECT_NEAR(std::sqrt(h.trace()), at.norm() * sigma.gyro, 1e-9);
    EXPECT_NEAR(at.dot(h * at), 0.0, 1e-12);  // no component along AT
  }
}

}  // namespace
}  // namespace gyrorts::geo

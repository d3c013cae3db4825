// error_model_test.cpp: the paper's formulas (Eq. 4, 6, 7, 9-11) against numerical propagation of
// the equations they come from (Eq. 3, 5, 8).
#include "geo/error_model.hpp"
#include "geo/angles.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <functional>

namespace gyrorts::geo {
namespace {

// Variance of f(x) for independent inputs with sigmas s, by central differences.
template <int n>
double propagate(const std::function<double(const Eigen::Matrix<double, n, 1>&)>& f,
                 const Eigen::Matrix<double, n, 1>& x, const Eigen::Matrix<double, n, 1>& s) {
  double var = 0.0;
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix<double, n, 1> plus = x;
    Eigen::Matrix<double, n, 1> minus = x;
    const double h = 1e-6 * std::max(1.0, std::abs(x(i)));
    plus(i) += h;
    minus(i) -= h;
    const double d = (f(plus) - f(minus)) / (2.0 * h);
    var += d * d * s(i) * s(i);
  }
  return var;
}

TEST(ErrorModel, SigmaDistanceIsAPlusBppm) {
  const sigma_model sigma;
  EXPECT_NEAR(sigma.sigma_distance(100.0), 0.0006 + 100.0e-6, 1e-15);
  EXPECT_NEAR(rad_to_arcsec(sigma.angle), 0.5, 1e-12);
  EXPECT_NEAR(rad_to_arcsec(sigma.gyro), 90.0, 1e-12);
}

TEST(ErrorModel, Eq7IsThePropagationOfDEqualsSCosTheta) {
  const double s = 93.7;
  const double theta = deg_to_rad(-7.5);
  const double ss = 0.0007;
  const double st = arcsec_to_rad(0.5);
  const auto d = [](const Eigen::Vector2d& x) {
    return x(0) * std::cos(x(1));
  };
  const double expected = propagate<2>(d, {s, theta}, {ss, st});
  EXPECT_NEAR(std::pow(eq7_sigma_d(ss, st, s, theta), 2), expected, 1e-9 * expected);
  EXPECT_EQ(eq10_sigma_d(ss, st, s, theta), eq7_sigma_d(ss, st, s, theta));
}

TEST(ErrorModel, Eq4IsThePropagationOfEq3) {
  // z_t = z_a - s_a sin(theta_1) + s_t sin(theta_2); inputs z_a, s_a, theta_1, s_t, theta_2.
  using v5 = Eigen::Matrix<double, 5, 1>;
  const auto z = [](const v5& x) {
    return x(0) - x(1) * std::sin(x(2)) + x(3) * std::sin(x(4));
  };
  const double st = arcsec_to_rad(0.5);
  v5 x;
  x << -312.4, 17.05, deg_to_rad(-4.0), 110.0, deg_to_rad(2.5);
  v5 s;
  s << 0.002, 0.00062, st, 0.00071, st;
  const double expected = propagate<5>(z, x, s);
  const double eq4 = eq4_sigma_z(0.002, st, x(1), x(2), 0.00062, x(3), x(4), 0.00071);
  EXPECT_NEAR(eq4 * eq4, expected, 1e-9 * expected);
}

TEST(ErrorModel, Eq6IsThePropagationOfEq5WithIndependentGyro) {
  // x_p = x_a - d cos(alpha + delta), with alpha's and the gyro's errors independent.
  using v5 = Eigen::Matrix<double, 5, 1>;
  const auto xp = [](const v5& x) {
    return x(0) - x(2) * std::cos(x(3) + x(4));
  };
  const auto yp = [](const v5& x) {
    return x(1) - x(2) * std::sin(x(3) + x(4));
  };
  const double sa = arcsec_to_rad(0.5);
  const double sg = arcsec_to_rad(90.0);
  v5 x;
  x << 100.0, 200.0, 17.0, deg_to_rad(280.0), 0.0;
  v5 s;
  s << 0.001, 0.0015, 0.0006, sa, sg;
  const horizontal_sigma p = eq6_station_sigma({0.001, 0.0015}, 17.0, x(3), 0.0006, sa, sg);
  EXPECT_NEAR(p.north * p.north, propagate<5>(xp, x, s), 1e-12);
  EXPECT_NEAR(p.east * p.east, propagate<5>(yp, x, s), 1e-12);
  EXPECT_NEAR(p.total(), std::hypot(p.north, p.east), 1e-15);
}

TEST(ErrorModel, Eq11IsEq6SubstitutedIntoEq9) {
  const double sa = arcsec_to_rad(0.5);
  const double sg = arcsec_to_rad(90.0);
  const horizontal_sigma cp{0.001, 0.002};
  const double a1 = deg_to_rad(280.0);
  const double a2 = deg_to_rad(84.0);
  const horizontal_sigma p = eq6_station_sigma(cp, 17.0, a1, 0.0006, sa, sg);
  const horizontal_sigma t9 = eq9_target_sigma(p, 93.0, a2, 0.0007, sa, sg);
  const horizontal_sigma t11 = eq11_target_sigma(cp, 17.0, a1, 0.0006, 93.0, a2, 0.0007, sa, sg);
  EXPECT_NEAR(t11.north, t9.north, 1e-15);
  EXPECT_NEAR(t11.east, t9.east, 1e-15);
  // The gyro term alone is sqrt(d_a^2 + d_t^2) * sigma_gyro in the total (as if independent).
  const horizontal_sigma gyro_only = eq11_target_sigma({}, 17.0, a1, 0.0, 93.0, a2, 0.0, 0.0, sg);
  EXPECT_NEAR(gyro_only.total(), std::hypot(17.0, 93.0) * sg, 1e-15);
}

TEST(ErrorModel, ControlPointCovariance) {
  sigma_model sigma;
  sigma.control_point_horizontal = 0.002;
  sigma.control_point_height = 0.003;
  const Eigen::Matrix3d c = sigma.control_point_covariance();
  EXPECT_DOUBLE_EQ(c(0, 0), 4e-6);
  EXPECT_DOUBLE_EQ(c(1, 1), 4e-6);
  EXPECT_DOUBLE_EQ(c(2, 2), 9e-6);
  EXPECT_EQ(c(0, 1), 0.0);
}

}  // namespace
}  // namespace gyrorts::geo

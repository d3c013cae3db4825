// error_model.cpp: the paper's error formulas as written (docs/method.md, Eq. 4, 6, 7, 9-11).
#include "geo/error_model.hpp"

#include <cmath>

namespace gyrorts::geo {

namespace {
double sq(double x) {
  return x * x;
}
}  // namespace

Eigen::Matrix3d sigma_model::control_point_covariance() const {
  return Eigen::Vector3d(sq(control_point_horizontal), sq(control_point_horizontal),
                         sq(control_point_height))
      .asDiagonal();
}

double horizontal_sigma::total() const {
  return std::hypot(north, east);
}

double eq4_sigma_z(double sigma_z_a, double sigma_theta, double slope_a, double theta_1,
                   double sigma_s_a, double slope_t, double theta_2, double sigma_s_t) {
  return std::sqrt(sq(sigma_z_a) + sq(sigma_theta) * sq(slope_a) * sq(std::cos(theta_1)) +
                   sq(sigma_s_a) * sq(std::sin(theta_1)) +
                   sq(sigma_theta) * sq(slope_t) * sq(std::cos(theta_2)) +
                   sq(sigma_s_t) * sq(std::sin(theta_2)));
}

double eq7_sigma_d(double sigma_s, double sigma_theta, double slope, double theta) {
  return std::sqrt(sq(sigma_s) * sq(std::cos(theta)) +
                   sq(sigma_theta) * sq(slope) * sq(std::sin(theta)));
}

horizontal_sigma eq6_station_sigma(horizontal_sigma control_point, double d_a, double alpha_1,
                                   double sigma_d_a, double sigma_alpha, double sigma_gyro) {
  const double c2 = sq(std::cos(alpha_1));
  const double s2 = sq(std::sin(alpha_1));
  const double angular = sq(d_a) * (sq(sigma_alpha) + sq(sigma_gyro));
  return {std::sqrt(sq(control_point.north) + c2 * sq(sigma_d_a) + s2 * angular),
          std::sqrt(sq(control_point.east) + s2 * sq(sigma_d_a) + c2 * angular)};
}

horizontal_sigma eq9_target_sigma(horizontal_sigma station, double d_t, double alpha_2,
                                  double sigma_d_t, double sigma_alpha, double sigma_gyro) {
  // Eq. 9 has the same form as Eq. 6, with the station in place of the control point.
  return eq6_station_sigma(station, d_t, alpha_2, sigma_d_t, sigma_alpha, sigma_gyro);
}

horizontal_sigma eq11_target_sigma(horizontal_sigma control_point, double d_a, double alpha_1,
                                   double sigma_d_a, double d_t, double alpha_2, double sigma_d_t,
                                   double sigma_alpha, double sigma_gyro) {
  const double c1 = sq(std::cos(alpha_1));
  const double s1 = sq(std::sin(alpha_1));
  const double c2 = sq(std::cos(alpha_2));
  const double s2 = sq(std::sin(alpha_2));
  const double angles = sq(sigma_alpha) + sq(sigma_gyro);
  const double north = sq(control_point.north) + c1 * sq(sigma_d_a) + c2 * sq(sigma_d_t) +
                       (sq(d_a) * s1 + sq(d_t) * s2) * angles;
  const double east = sq(control_point.east) + s1 * sq(sigma_d_a) + s2 * sq(sigma_d_t) +
                      (sq(d_a) * c1 + sq(d_t) * c2) * angles;
  return {std::sqrt(north), std::sqrt(east)};
}

}  // namespace gyrorts::geo

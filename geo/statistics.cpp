// statistics.cpp: error, RMSE, covariance about the truth, ellipse, gyro error (docs/method.md).
#include "geo/statistics.hpp"

#include <cmath>
#include <stdexcept>

namespace gyrorts::geo {

namespace {
void require_records(std::span<const grid_point> measured) {
  if (measured.empty()) throw std::invalid_argument("statistics need at least one record");
}
}  // namespace

double error_3d(const grid_point& measured, const grid_point& truth) {
  const double dn = measured.northing - truth.northing;
  const double de = measured.easting - truth.easting;
  const double dh = measured.height - truth.height;
  return std::sqrt(dn * dn + de * de + dh * dh);
}

double rmse(std::span<const grid_point> measured, const grid_point& truth) {
  return rmse_per_axis(measured, truth).total;
}

axis_rmse rmse_per_axis(std::span<const grid_point> measured, const grid_point& truth) {
  require_records(measured);
  double sn = 0.0;
  double se = 0.0;
  double sh = 0.0;
  for (const grid_point& p : measured) {
    sn += (p.northing - truth.northing) * (p.northing - truth.northing);
    se += (p.easting - truth.easting) * (p.easting - truth.easting);
    sh += (p.height - truth.height) * (p.height - truth.height);
  }
  const double n = static_cast<double>(measured.size());
  return {std::sqrt(sn / n), std::sqrt(se / n), std::sqrt(sh / n), std::sqrt((sn + se + sh) / n)};
}

double relative_rmse(double rmse_value, double distance) {
  if (!(distance > 0.0)) throw std::invalid_argument("relative RMSE needs a positive distance");
  return rmse_value / distance;
}

Eigen::Matrix2d covariance_about_truth(std::span<const grid_point> measured,
                                       const grid_point& truth) {
  require_records(measured);
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  for (const grid_point& p : measured) {
    const Eigen::Vector2d e(p.northing - truth.northing, p.easting - truth.easting);
    sum += e * e.transpose();
  }
  return sum / static_cast<double>(measured.size());
}

error_ellipse error_ellipse_of(const Eigen::Matrix2d& q) {
  const double qxx = q(0, 0);
  const double qyy = q(1, 1);
  const double qxy = 0.5 * (q(0, 1) + q(1, 0));
  const double k = std::sqrt((qxx - qyy) * (qxx - qyy) + 4.0 * qxy * qxy);  // Eq. 24a
  error_ellipse out;
  out.major = std::sqrt(0.5 * (qxx + qyy + k));                 // Eq. 24b
  out.minor = std::sqrt(std::max(0.0, 0.5 * (qxx + qyy - k)));  // Eq. 24c
  // Eq. 24d, with atan2 choosing the major axis among the two solutions of tan 2phi.
  out.phi = 0.5 * std::atan2(2.0 * qxy, qxx - qyy);
  return out;
}

double gyro_error_estimate(double major, double distance) {
  return std::atan(major / distance);
}

}  // namespace gyrorts::geo

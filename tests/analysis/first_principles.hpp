// first_principles.hpp: the paper's Eq. 21-24 and Table 4 written out for the tests, independently
// of geo/statistics and service/analysis (long double sums, the ellipse's axis as an eigenvector).
#pragma once

#include "geo/types.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace gyrorts::testing {

constexpr double arcsec_per_rad = 180.0 * 3600.0 / std::numbers::pi;

struct expected_tables {
  double rmse_north = 0, rmse_east = 0, rmse_height = 0, rmse_3d = 0;
  double distance = 0, relative_rmse = 0;
  double q_nn = 0, q_ee = 0, q_ne = 0;
  double major = 0, minor = 0, phi = 0;
  double gyro_arcsec = 0;
};

inline expected_tables expected_from_first_principles(const std::vector<geo::grid_point>& fixes,
                                                      const geo::grid_point& truth,
                                                      const geo::grid_point& control) {
  long double sn = 0, se = 0, sh = 0, sne = 0;
  for (const auto& p : fixes) {
    const long double dn = p.northing - truth.northing, de = p.easting - truth.easting,
                      dh = p.height - truth.height;
    sn += dn * dn;
    se += de * de;
    sh += dh * dh;
    sne += dn * de;
  }
  const auto n = static_cast<long double>(fixes.size());
  expected_tables x;
  // Eq. 21 and 22, per axis and in 3D.
  x.rmse_north = static_cast<double>(std::sqrt(sn / n));
  x.rmse_east = static_cast<double>(std::sqrt(se / n));
  x.rmse_height = static_cast<double>(std::sqrt(sh / n));
  x.rmse_3d = static_cast<double>(std::sqrt((sn + se + sh) / n));
  x.distance = std::sqrt(std::pow(truth.northing - control.northing, 2) +
                         std::pow(truth.easting - control.easting, 2) +
                         std::pow(truth.height - control.height, 2));
  x.relative_rmse = x.rmse_3d / x.distance;
  // Eq. 23: about the truth, divided by n.
  x.q_nn = static_cast<double>(sn / n);
  x.q_ee = static_cast<double>(se / n);
  x.q_ne = static_cast<double>(sne / n);
  // Eq. 24a-c.
  const double k = std::sqrt((x.q_nn - x.q_ee) * (x.q_nn - x.q_ee) + 4.0 * x.q_ne * x.q_ne);
  x.major = std::sqrt((x.q_nn + x.q_ee + k) / 2.0);
  x.minor = std::sqrt((x.q_nn + x.q_ee - k) / 2.0);
  // The major axis as the eigenvector (Qne, E^2 - Qnn) of Q, rather than Eq. 24d's half angle;
  // its azimuth from north towards east in (-pi/2, pi/2].
  x.phi = std::atan((x.major * x.major - x.q_nn) / x.q_ne);
  // Table 4.
  x.gyro_arcsec = std::atan(x.major / x.distance) * arcsec_per_rad;
  return x;
}

// Equal to 1e-9 of the value (and to 1e-9 absolutely).
inline void expect_relative(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, 1e-9 * std::max(1.0, std::abs(want))) << what;
  EXPECT_NEAR(got, want, 1e-9 * std::abs(want)) << what << " (relative)";
}

}  // namespace gyrorts::testing

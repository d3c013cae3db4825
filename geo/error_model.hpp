// error_model.hpp: sigma model and the paper's error formulas (docs/method.md, Eq. 4, 6, 7, 9-11).
#pragma once

#include "geo/angles.hpp"

#include <Eigen/Core>

namespace gyrorts::geo {

// A-priori sigmas. Angles in rad, distances in m.
struct sigma_model {
  double angle = arcsec_to_rad(0.5);      // hz and v
  double distance_a = 0.0006;             // m
  double distance_b_ppm = 1.0;            // ppm of the distance
  double gyro = arcsec_to_rad(90.0);      // sigma of omega from a gyro run (gyro constant included)
  double control_point_horizontal = 0.0;  // sigma of a control point's northing and easting, m
  double control_point_height = 0.0;      // sigma of a control point's height, m

  // a + b * s.
  double sigma_distance(double slope) const { return distance_a + distance_b_ppm * 1e-6 * slope; }
  // diag(cp_h^2, cp_h^2, cp_z^2) in (northing, easting, height).
  Eigen::Matrix3d control_point_covariance() const;
};

// Northing and easting sigmas (the paper's sigma_x, sigma_y), m.
struct horizontal_sigma {
  double north = 0.0;
  double east = 0.0;
  double total() const;  // sqrt(north^2 + east^2)
};

// The paper's formulas as written. theta is the paper's vertical angle (pi/2 - v, positive up).

// Eq. 4: sigma of the target's height.
double eq4_sigma_z(double sigma_z_a, double sigma_theta, double slope_a, double theta_1,
                   double sigma_s_a, double slope_t, double theta_2, double sigma_s_t);
// Eq. 7 (and Eq. 10, the same for the target): sigma of the horizontal distance.
double eq7_sigma_d(double sigma_s, double sigma_theta, double slope, double theta);
inline double eq10_sigma_d(double sigma_s, double sigma_theta, double slope, double theta) {
  return eq7_sigma_d(sigma_s, sigma_theta, slope, theta);
}
// Eq. 6: the station's horizontal sigma from the backsight to A.
horizontal_sigma eq6_station_sigma(horizontal_sigma control_point, double d_a, double alpha_1,
                                   double sigma_d_a, double sigma_alpha, double sigma_gyro);
// Eq. 9: the target's horizontal sigma from the station's.
horizontal_sigma eq9_target_sigma(horizontal_sigma station, double d_t, double alpha_2,
                                  double sigma_d_t, double sigma_alpha, double sigma_gyro);
// Eq. 11: Eq. 6 substituted into Eq. 9 (the gyro term counted twice, as if independent).
horizontal_sigma eq11_target_sigma(horizontal_sigma control_point, double d_a, double alpha_1,
                                   double sigma_d_a, double d_t, double alpha_2, double sigma_d_t,
                                   double sigma_alpha, double sigma_gyro);

}  // namespace gyrorts::geo

// polar.cpp: backsight set-up and polar fix, with first-order propagation by fixed-size Jacobians.
#include "geo/polar.hpp"

#include <cmath>

namespace gyrorts::geo {

namespace {

// One sight reduced to the grid, with the Jacobian of (dN, dE, dH) with respect to (hz, v, s) for
// the vector from the instrument's mark to the reflector's mark along grid azimuth hz + omega.
struct reduced_sight {
  Eigen::Vector3d delta;    // (dN, dE, dH)
  Eigen::Matrix3d d_obs;    // d delta / d (hz, v, s)
  Eigen::Vector3d d_omega;  // d delta / d omega
};

reduced_sight reduce(const polar_observation& obs, double omega, double instrument_height,
                     double reflector_height, const reduction_params& params) {
  const double g = grid_reduction_factor(params);
  const double sin_v = std::sin(obs.v);
  const double cos_v = std::cos(obs.v);
  const double d = obs.slope * sin_v;
  const double alpha = obs.hz + omega;
  const double ca = std::cos(alpha);
  const double sa = std::sin(alpha);
  const double curvature = (1.0 - params.refraction_k) / params.earth_radius;

  reduced_sight out;
  out.delta << g * d * ca, g * d * sa,
      obs.slope * cos_v + 0.5 * curvature * d * d + instrument_height - reflector_height;
  const double dd_dv = obs.slope * cos_v;
  const double dd_ds = sin_v;
  // Columns: hz, v, s.
  out.d_obs << -g * d * sa, g * ca * dd_dv, g * ca * dd_ds,  //
      g * d * ca, g * sa * dd_dv, g * sa * dd_ds,            //
      0.0, -obs.slope * sin_v + curvature * d * dd_dv, cos_v + curvature * d * dd_ds;
  out.d_omega << -g * d * sa, g * d * ca, 0.0;
  return out;
}

Eigen::Matrix3d observation_covariance(const polar_observation& obs, const sigma_model& sigma) {
  const double sa2 = sigma.angle * sigma.angle;
  const double sd = sigma.sigma_distance(obs.slope);
  return Eigen::Vector3d(sa2, sa2, sd * sd).asDiagonal();
}

}  // namespace

station_setup backsight_setup(const grid_point& control_point, const polar_observation& to_cp,
                              double instrument_height, double reflector_height, double omega,
                              const reduction_params& params, const sigma_model& sigma,
                              const Eigen::Matrix3d& control_point_cov) {
  const reduced_sight r = reduce(to_cp, omega, instrument_height, reflector_height, params);
  station_setup out;
  out.station = {control_point.northing - r.delta.x(), control_point.easting - r.delta.y(),
                 control_point.height - r.delta.z()};
  out.omega = omega;
  out.instrument_height = instrument_height;

  // x = (N, E, H, omega) = f(A, obs, omega): the Jacobian blocks for each independent input.
  Eigen::Matrix<double, 4, 3> j_cp = Eigen::Matrix<double, 4, 3>::Zero();
  j_cp.topRows<3>().setIdentity();
  Eigen::Matrix<double, 4, 3> j_obs = Eigen::Matrix<double, 4, 3>::Zero();
  j_obs.topRows<3>() = -r.d_obs;
  Eigen::Vector4d j_omega;
  j_omega << -r.d_omega, 1.0;

  out.covariance = j_cp * control_point_cov * j_cp.transpose() +
                   j_obs * observation_covariance(to_cp, sigma) * j_obs.transpose() +
                   (sigma.gyro * sigma.gyro) * j_omega * j_omega.transpose();
  return out;
}

polar_fix compute_fix(const station_setup& setup, const polar_observation& obs,
                      double reflector_height, const reduction_params& params,
                      const sigma_model& sigma) {
  const reduced_sight r =
      reduce(obs, setup.omega, setup.instrument_height, reflector_height, params);
  polar_fix out;
  out.position = {setup.station.northing + r.delta.x(), setup.station.easting + r.delta.y(),
                  setup.station.height + r.delta.z()};

  Eigen::Matrix<double, 3, 4> j_setup;
  j_setup.leftCols<3>().setIdentity();
  j_setup.col(3) = r.d_omega;
  out.observation_covariance = r.d_obs * observation_covariance(obs, sigma) * r.d_obs.transpose();
  out.covariance = j_setup * setup.covariance * j_setup.transpose() + out.observation_covariance;
  return out;
}

}  // namespace gyrorts::geo

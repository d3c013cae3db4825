// kalman.cpp: constant-velocity Kalman filter with a chi-square innovation gate (fixed-size Eigen).
#include "geo/kalman.hpp"

#include "geo/angles.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <stdexcept>

namespace gyrorts::geo {

namespace {

using matrix6 = Eigen::Matrix<double, 6, 6>;

void propagate(kalman_state& s, double t, double accel_sigma) {
  const double dt = t - s.t;
  if (!(dt > 0.0)) return;
  matrix6 f = matrix6::Identity();
  f.topRightCorner<3, 3>().diagonal().setConstant(dt);
  // Piecewise constant white acceleration with sigma accel_sigma per axis.
  const double q = accel_sigma * accel_sigma;
  matrix6 qm = matrix6::Zero();
  qm.topLeftCorner<3, 3>().diagonal().setConstant(q * dt * dt * dt * dt / 4.0);
  qm.topRightCorner<3, 3>().diagonal().setConstant(q * dt * dt * dt / 2.0);
  qm.bottomLeftCorner<3, 3>().diagonal().setConstant(q * dt * dt * dt / 2.0);
  qm.bottomRightCorner<3, 3>().diagonal().setConstant(q * dt * dt);
  s.position.northing += dt * s.velocity.x();
  s.position.easting += dt * s.velocity.y();
  s.position.height += dt * s.velocity.z();
  s.covariance = f * s.covariance * f.transpose() + qm;
  s.t = t;
}

Eigen::Vector3d as_vector(const grid_point& p) {
  return {p.northing, p.easting, p.height};
}

}  // namespace

cv_kalman::cv_kalman(const kalman_params& params) : params_(params) {}

void cv_kalman::predict(double t) {
  if (initialised_) propagate(state_, t, params_.process_noise);
}

update_result cv_kalman::update(double t, const grid_point& position, const Eigen::Matrix3d& r) {
  const auto restart = [&] {
    state_ = kalman_state{};
    state_.t = t;
    state_.position = position;
    state_.covariance.topLeftCorner<3, 3>() = r;
    state_.covariance.bottomRightCorner<3, 3>().diagonal().setConstant(
        params_.initial_velocity_sigma * params_.initial_velocity_sigma);
    initialised_ = true;
    rejections_ = 0;
  };
  if (!initialised_) {
    restart();
    return {true, 0.0};
  }
  propagate(state_, t, params_.process_noise);

  const Eigen::Vector3d innovation = as_vector(position) - as_vector(state_.position);
  const Eigen::Matrix3d s = state_.covariance.topLeftCorner<3, 3>() + r;
  const Eigen::LLT<Eigen::Matrix3d> llt(s);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("innovation covariance not positive");
  const double nis = innovation.dot(llt.solve(innovation));
  if (nis > params_.gate) {
    if (++rejections_ > params_.max_consecutive_rejections) {
      restart();
      return {true, nis};
    }
    return {false, nis};
  }
  rejections_ = 0;

  // K = P H^T S^-1 with H = [I 0]; Joseph form keeps P symmetric and positive.
  const Eigen::Matrix<double, 6, 3> pht = state_.covariance.leftCols<3>();
  const Eigen::Matrix<double, 6, 3> gain = llt.solve(pht.transpose()).transpose();
  const Eigen::Matrix<double, 6, 1> dx = gain * innovation;
  state_.position.northing += dx(0);
  state_.position.easting += dx(1);
  state_.position.height += dx(2);
  state_.velocity += dx.tail<3>();
  matrix6 i_kh = matrix6::Identity();
  i_kh.leftCols<3>() -= gain;
  state_.covariance = i_kh * state_.covariance * i_kh.transpose() + gain * r * gain.transpose();
  return {true, nis};
}

kalman_state cv_kalman::state_at(double t) const {
  if (!initialised_) throw std::logic_error("cv_kalman::state_at before the first fix");
  kalman_state s = state_;
  propagate(s, t, params_.process_noise);
  return s;
}

pointing cv_kalman::predicted_direction(const station_setup& setup, double t,
                                        double reflector_height,
                                        const reduction_params& params) const {
  const kalman_state s = state_at(t);
  const double dn = s.position.northing - setup.station.northing;
  const double de = s.position.easting - setup.station.easting;
  const slope_zenith sz =
      slope_and_zenith_from_grid(std::hypot(dn, de), s.position.height - setup.station.height,
                                 setup.instrument_height, reflector_height, params);
  return {normalize_2pi(std::atan2(de, dn) - setup.omega), sz.zenith, sz.slope};
}

}  // namespace gyrorts::geo

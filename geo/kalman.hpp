// kalman.hpp: constant-velocity Kalman filter of one target with a chi-square innovation gate.
#pragma once

#include "geo/polar.hpp"
#include "geo/reductions.hpp"
#include "geo/types.hpp"

#include <Eigen/Core>

namespace gyrorts::geo {

// 99.9 % quantile of the chi-square distribution with 3 degrees of freedom.
inline constexpr double chi2_3dof_999 = 16.266236196238129;

struct kalman_params {
  double process_noise = 0.05;          // sigma of the (piecewise constant) acceleration, m/s^2
  double gate = chi2_3dof_999;          // reject an update whose NIS exceeds this
  double initial_velocity_sigma = 0.5;  // m/s, per axis, at the first fix
  int max_consecutive_rejections = 5;   // after this many rejections in a row, restart on the fix
};

struct update_result {
  bool accepted = false;
  double nis = 0.0;  // normalised innovation squared (0 for the first fix)
};

// Position, velocity and their 6x6 covariance (N, E, H, vN, vE, vH) at time t (seconds).
struct kalman_state {
  double t = 0.0;
  grid_point position;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

// Direction to point the telescope at: hz (circle reading), v (zenith) and the expected slope.
struct pointing {
  double hz = 0.0;
  double v = 0.0;
  double slope = 0.0;
};

// Times are seconds on any monotonic scale (the fix's measurement epoch). No heap allocation.
class cv_kalman {
 public:
  explicit cv_kalman(const kalman_params& params = {});

  bool initialised() const { return initialised_; }
  void reset() { initialised_ = false; }

  // Advances the state to t (no-op for t at or before the current state's time).
  void predict(double t);
  // Predicts to t, then gates and applies the fix with measurement covariance r (from compute_fix).
  // The first fix initialises the filter and is accepted.
  update_result update(double t, const grid_point& position, const Eigen::Matrix3d& r);

  // The state predicted to t without changing the filter. Requires initialised().
  kalman_state state_at(double t) const;
  const kalman_state& state() const { return state_; }

  // The predicted target's direction from a set-up at time t (for re-pointing at a lost prism).
  pointing predicted_direction(const station_setup& setup, double t, double reflector_height,
                               const reduction_params& params) const;

 private:
  kalman_params params_;
  kalman_state state_;
  bool initialised_ = false;
  int rejections_ = 0;
};

}  // namespace gyrorts::geo

// setup_error_filter.hpp: the fused track's Kalman filter: the target's position and velocity and,
// as states of their own, each station's set-up error (its mark and orientation).
#pragma once

#include "geo/kalman.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace gyrorts::service::fusion {

// The set-up a fix was computed from: its id, the station's mark and the covariance of its error
// over (northing, easting, height, omega), m^2, m*rad, rad^2.
struct setup_prior {
  std::int64_t id = 0;
  Eigen::Vector3d station = Eigen::Vector3d::Zero();
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
};

// One station's fix as the filter takes it (grid: northing, easting, height; m, m^2).
struct filter_measurement {
  std::string station;
  double t = 0.0;  // s on the track's time axis
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // The fix's full covariance: its set-up's error and its own sight's.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  // The sight's own part, and the set-up: when given, the set-up's error is a state of the filter
  // (common to every fix of that set-up) and only the sight's part is noise of this fix; when not,
  // the full covariance is.
  Eigen::Matrix3d observation_covariance = Eigen::Matrix3d::Zero();
  std::optional<setup_prior> setup;
};

struct setup_error_filter_params {
  double process_noise = 0.5;  // m/s^2: sigma of the target's (piecewise constant) acceleration
  double gate = geo::chi2_3dof_999;
  double initial_velocity_sigma = 0.5;  // m/s, per axis
  int max_consecutive_rejections = 5;   // then the target's state starts again on the fix
};

// State: target position (3), velocity (3), then four per station: the error of its set-up's
// northing, easting, height and omega. A fix of station s measures
//   z = p + J_s b_s + e,  J_s = [I | (-(E - E_s), N - N_s, 0)^T],
// the set-up error b_s moving the fix with the mark and rotating it about the mark. Each station's
// error starts from its set-up's covariance, with no correlation to anything, and starts again
// when a fix comes from a new set-up; it has no process noise (a set-up's error is constant).
// Fixes of two stations of the same prism make the difference of their errors observable, and the
// changing geometry as the target moves, each one's: the covariance of the target's position is
// the marginal one, the set-up errors included.
class setup_error_filter {
 public:
  explicit setup_error_filter(const setup_error_filter_params& params = {});

  bool initialised() const { return initialised_; }
  // The target's state starts again on the next fix; the stations' set-up errors are kept.
  void reset() { initialised_ = false; }

  // Predicts to m.t (not backwards), gates (chi-square of the innovation) and applies the fix.
  // The first fix, or one after max_consecutive_rejections in a row, (re)starts the target's
  // state and is accepted. Throws std::invalid_argument when the innovation covariance is not
  // positive definite.
  geo::update_result update(const filter_measurement& m);

  double t() const { return t_; }
  Eigen::Vector3d position() const { return x_.head<3>(); }
  Eigen::Vector3d velocity() const { return x_.segment<3>(3); }
  Eigen::Matrix3d position_covariance() const { return p_.topLeftCorner<3, 3>(); }
  Eigen::Matrix3d velocity_covariance() const { return p_.block<3, 3>(3, 3); }

  struct setup_error {
    std::int64_t setup = 0;
    Eigen::Vector4d error = Eigen::Vector4d::Zero();  // northing, easting, height (m), omega (rad)
    Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  };
  // The station's set-up error as estimated so far; none before its first fix with a set-up.
  std::optional<setup_error> setup_error_of(const std::string& station) const;

 private:
  struct station_block {
    Eigen::Index offset = 0;
    std::int64_t setup = 0;
  };
  void predict(double t);
  // The station's block, added or started again for a new set-up.
  Eigen::Index block_for(const std::string& station, const setup_prior& setup);
  void start(const filter_measurement& m, Eigen::Index block, const Eigen::Matrix<double, 3, 4>& j,
             const Eigen::Matrix3d& r);

  setup_error_filter_params params_;
  bool initialised_ = false;
  int rejections_ = 0;
  double t_ = 0.0;
  Eigen::VectorXd x_ = Eigen::VectorXd::Zero(6);
  Eigen::MatrixXd p_ = Eigen::MatrixXd::Zero(6, 6);
  std::map<std::string, station_block, std::less<>> stations_;
};

}  // namespace gyrorts::service::fusion

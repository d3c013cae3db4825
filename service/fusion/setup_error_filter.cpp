// setup_error_filter.cpp: constant-velocity target with per-station set-up error states (dynamic
// size: 6 + 4 per station), chi-square gate, Joseph-form update.
#include "service/fusion/setup_error_filter.hpp"

#include <Eigen/Cholesky>

#include <stdexcept>

namespace gyrorts::service::fusion {

namespace {

// J = [I | d z / d omega]: a set-up error moves the fix with the mark and turns it about the mark.
Eigen::Matrix<double, 3, 4> setup_jacobian(const Eigen::Vector3d& fix,
                                           const Eigen::Vector3d& station) {
  Eigen::Matrix<double, 3, 4> j = Eigen::Matrix<double, 3, 4>::Zero();
  j.leftCols<3>().setIdentity();
  j(0, 3) = -(fix.y() - station.y());
  j(1, 3) = fix.x() - station.x();
  return j;
}

void symmetrise(Eigen::MatrixXd& p) {
  Eigen::MatrixXd s = 0.5 * (p + p.transpose());
  p.swap(s);
}

}  // namespace

setup_error_filter::setup_error_filter(const setup_error_filter_params& params) : params_(params) {}

void setup_error_filter::predict(double t) {
  const double dt = t - t_;
  if (!(dt > 0.0)) return;
  x_.head<3>() += dt * x_.segment<3>(3);
  // P <- F P F^T with F = [I dt I; 0 I] on the target's block, the identity on the set-ups'.
  p_.middleRows(0, 3) += dt * p_.middleRows(3, 3);
  p_.middleCols(0, 3) += dt * p_.middleCols(3, 3);
  // Piecewise constant white acceleration.
  const double q = params_.process_noise * params_.process_noise;
  for (int i = 0; i < 3; ++i) {
    p_(i, i) += q * dt * dt * dt * dt / 4.0;
    p_(i, i + 3) += q * dt * dt * dt / 2.0;
    p_(i + 3, i) += q * dt * dt * dt / 2.0;
    p_(i + 3, i + 3) += q * dt * dt;
  }
  t_ = t;
}

Eigen::Index setup_error_filter::block_for(const std::string& station, const setup_prior& setup) {
  auto it = stations_.find(station);
  if (it == stations_.end()) {
    const Eigen::Index n = x_.size();
    x_.conservativeResize(n + 4);
    p_.conservativeResize(n + 4, n + 4);
    p_.bottomRows(4).setZero();
    p_.rightCols(4).setZero();
    it = stations_.emplace(station, station_block{n, setup.id - 1}).first;
  }
  station_block& b = it->second;
  if (b.setup != setup.id) {
    // A new set-up: its error is its own, unrelated to the previous one's or the target's.
    x_.segment<4>(b.offset).setZero();
    p_.middleRows(b.offset, 4).setZero();
    p_.middleCols(b.offset, 4).setZero();
    p_.block<4, 4>(b.offset, b.offset) = setup.covariance;
    b.setup = setup.id;
  }
  return b.offset;
}

void setup_error_filter::start(const filter_measurement& m, Eigen::Index block,
                               const Eigen::Matrix<double, 3, 4>& j, const Eigen::Matrix3d& r) {
  // p = z - J b - e: the target's error is -J times the set-up's error, less the sight's.
  p_.topRows(6).setZero();
  p_.leftCols(6).setZero();
  x_.segment<3>(3).setZero();
  if (block >= 0) {
    x_.head<3>() = m.position - j * x_.segment<4>(block);
    const Eigen::Index n = x_.size();
    const Eigen::MatrixXd cross = -j * p_.block(block, 6, 4, n - 6);
    p_.block(0, 6, 3, n - 6) = cross;
    p_.block(6, 0, n - 6, 3) = cross.transpose();
    p_.topLeftCorner<3, 3>() = j * p_.block<4, 4>(block, block) * j.transpose() + r;
  } else {
    x_.head<3>() = m.position;
    p_.topLeftCorner<3, 3>() = r;
  }
  const double v = params_.initial_velocity_sigma;
  p_.block<3, 3>(3, 3).diagonal().setConstant(v * v);
  t_ = m.t;
  initialised_ = true;
  rejections_ = 0;
}

geo::update_result setup_error_filter::update(const filter_measurement& m) {
  Eigen::Index block = -1;
  Eigen::Matrix<double, 3, 4> j = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Matrix3d r = m.covariance;
  if (m.setup) {
    block = block_for(m.station, *m.setup);
    j = setup_jacobian(m.position, m.setup->station);
    r = m.observation_covariance;
  }
  if (!initialised_) {
    start(m, block, j, r);
    return {true, 0.0};
  }
  predict(m.t);

  // H = [I 0 .. J_s(the station's block) .. 0]; P H^T and H P H^T without forming H.
  Eigen::MatrixXd pht = p_.leftCols(3);
  Eigen::Vector3d predicted = x_.head<3>();
  if (block >= 0) {
    pht += p_.middleCols(block, 4) * j.transpose();
    predicted += j * x_.segment<4>(block);
  }
  Eigen::Matrix3d s = pht.topRows<3>() + r;
  if (block >= 0) s += j * pht.middleRows(block, 4);
  s = 0.5 * (s + s.transpose()).eval();
  const Eigen::LLT<Eigen::Matrix3d> llt(s);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("innovation covariance not positive");
  const Eigen::Vector3d innovation = m.position - predicted;
  const double nis = innovation.dot(llt.solve(innovation));
  if (nis > params_.gate) {
    if (++rejections_ > params_.max_consecutive_rejections) {
      start(m, block, j, r);
      return {true, nis};
    }
    return {false, nis};
  }
  rejections_ = 0;

  const Eigen::MatrixXd gain = llt.solve(pht.transpose()).transpose();  // N x 3
  x_ += gain * innovation;
  // Joseph form: P <- (I - K H) P (I - K H)^T + K R K^T, with A = (I - K H) P = P - K (P H^T)^T.
  Eigen::MatrixXd a = p_;
  a.noalias() -= gain * pht.transpose();
  Eigen::MatrixXd aht = a.leftCols(3);
  if (block >= 0) aht += a.middleCols(block, 4) * j.transpose();
  p_ = a;
  p_.noalias() -= aht * gain.transpose();
  p_.noalias() += gain * r * gain.transpose();
  symmetrise(p_);
  return {true, nis};
}

std::optional<setup_error_filter::setup_error> setup_error_filter::setup_error_of(
    const std::string& station) const {
  const auto it = stations_.find(station);
  if (it == stations_.end()) return std::nullopt;
  const Eigen::Index o = it->second.offset;
  return setup_error{it->second.setup, x_.segment<4>(o), p_.block<4, 4>(o, o)};
}

}  // namespace gyrorts::service::fusion

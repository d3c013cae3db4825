// consistency.cpp: the chi-square of two stations' fixes and the per-pair alert bookkeeping.
#include "service/fusion/consistency.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace gyrorts::service::fusion {

std::optional<comparison> compare(const Eigen::Vector3d& p_a, const Eigen::Matrix3d& c_a,
                                  const Eigen::Vector3d& p_b, const Eigen::Matrix3d& c_b,
                                  double threshold) {
  const Eigen::Vector3d d = p_a - p_b;
  const Eigen::Matrix3d c = c_a + c_b;
  const Eigen::LLT<Eigen::Matrix3d> llt(c);
  if (llt.info() != Eigen::Success || !d.allFinite()) return std::nullopt;
  comparison out;
  out.chi2 = d.dot(llt.solve(d));
  if (!std::isfinite(out.chi2) || out.chi2 < 0.0) return std::nullopt;
  out.distance = d.norm();
  out.failed = out.chi2 > threshold;
  return out;
}

std::optional<alert_change> pair_monitor::record(const std::string& a, const std::string& b,
                                                 const comparison& c) {
  auto key = a < b ? std::pair(a, b) : std::pair(b, a);
  auto& p = pairs_[key];
  p.failures.push_back(c.failed);
  while (p.failures.size() > params_.window) p.failures.pop_front();
  const auto failed =
      static_cast<std::size_t>(std::count(p.failures.begin(), p.failures.end(), true));
  const bool raise = !p.alert && failed >= params_.alert_after;
  const bool clear = p.alert && failed < params_.clear_below;
  if (!raise && !clear) return std::nullopt;
  p.alert = raise;
  alert_change out;
  out.station_a = key.first;
  out.station_b = key.second;
  out.raised = raise;
  out.failures = failed;
  out.of = p.failures.size();
  out.chi2 = c.chi2;
  out.distance = c.distance;
  return out;
}

bool pair_monitor::alerting(const std::string& a, const std::string& b) const {
  const auto it = pairs_.find(a < b ? std::pair(a, b) : std::pair(b, a));
  return it != pairs_.end() && it->second.alert;
}

}  // namespace gyrorts::service::fusion

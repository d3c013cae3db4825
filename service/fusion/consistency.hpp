// consistency.hpp: do two stations agree on one prism? Chi-square of their fixes near one epoch.
#pragma once

#include "service/fusion/fusion_params.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>

namespace gyrorts::service::fusion {

// One comparison of station a's fix against station b's, b's moved to a's epoch.
struct comparison {
  double chi2 = 0.0;
  double distance = 0.0;  // m, |difference| (3D)
  bool failed = false;
};

// d = p_a - p_b, C = C_a + C_b (+ the move of b to a's epoch, folded into C_b by the caller);
// chi2 = d' C^-1 d. nullopt when C is not positive definite.
std::optional<comparison> compare(const Eigen::Vector3d& p_a, const Eigen::Matrix3d& c_a,
                                  const Eigen::Vector3d& p_b, const Eigen::Matrix3d& c_b,
                                  double threshold);

// A change of a pair's alert: raised (with the figures that raised it) or cleared.
struct alert_change {
  std::string target;
  std::string station_a, station_b;  // in name order
  bool raised = false;
  std::size_t failures = 0, of = 0;  // failures among the last `of` comparisons
  double chi2 = 0.0;                 // the last comparison's
  double distance = 0.0;             // m, the last comparison's
};

// The recent comparisons of each pair of stations on one target; raises an alert when a pair
// fails `alert_after` of its last `window` comparisons, clears it under `clear_below`.
class pair_monitor {
 public:
  explicit pair_monitor(const consistency_params& params = {}) : params_(params) {}

  std::optional<alert_change> record(const std::string& a, const std::string& b,
                                     const comparison& c);
  bool alerting(const std::string& a, const std::string& b) const;

 private:
  struct pair_state {
    std::deque<bool> failures;
    bool alert = false;
  };
  consistency_params params_;
  std::map<std::pair<std::string, std::string>, pair_state> pairs_;
};

}  // namespace gyrorts::service::fusion

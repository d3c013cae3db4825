// target_fusion.hpp: one track of a target from every station's fixes (a constant-velocity Kalman
// filter with each station's set-up error as a state, fed in epoch order), with the stations'
// pairwise consistency check.
#pragma once

#include "service/fix.hpp"
#include "service/fusion/consistency.hpp"
#include "service/fusion/fusion_params.hpp"
#include "service/fusion/setup_error_filter.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::service::fusion {

// One station's fix as the fusion takes it: epoch, position and its covariance (grid, m, m^2),
// and, when known, the set-up it was computed from with the sight's own part of the covariance.
struct station_fix {
  std::string station;
  clock::time_point t;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // northing, easting, height
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d observation_covariance = Eigen::Matrix3d::Zero();
  std::optional<setup_prior> setup;
};

// The fused track after one update.
struct fused_fix {
  std::string target;
  std::int64_t seq = 0;  // per target, from 1, increasing
  clock::time_point t;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  std::vector<std::string> stations;  // those whose fixes it holds (within station_timeout)
  std::string updated_by;             // the station whose fix made this update
};

struct fusion_output {
  std::vector<fused_fix> fixes;
  std::vector<alert_change> alerts;
};

struct fusion_counters {
  std::uint64_t taken = 0;     // fixes used by the filter
  std::uint64_t late = 0;      // fixes older than the track when they came (not used)
  std::uint64_t rejected = 0;  // fixes the filter's gate refused
  std::uint64_t invalid = 0;   // fixes without a usable covariance
  std::uint64_t restarts = 0;  // the track started again after a gap
};

// Whether `f` may feed a fused track: a measured, accepted fix (not predicted, not after a tilt
// jump before the new set-up, not refused by the station's own filter).
bool usable(const fix& f);
station_fix station_fix_of(const fix& f);

class target_fusion {
 public:
  target_fusion(std::string target, const fusion_params& params = {});

  // Takes one station's fix and releases every buffered fix that is ready, in epoch order: one
  // whose epoch every other contributing station has passed, or older than the newest epoch by
  // the reorder window.
  fusion_output add(const station_fix& f);
  // Releases every buffered fix older than `now` by the reorder window (a station that went
  // quiet does not hold the track back longer).
  fusion_output flush(clock::time_point now);

  const fusion_counters& counters() const { return counters_; }
  // A station's set-up error as the track estimates it (none before its first fix with a set-up).
  std::optional<setup_error_filter::setup_error> setup_error_of(const std::string& station) const {
    return filter_.setup_error_of(station);
  }
  const std::string& target() const { return target_; }
  std::int64_t last_seq() const { return seq_; }

 private:
  void release(const station_fix& f, fusion_output& out);
  void release_ready(bool all_before_window, clock::time_point limit, fusion_output& out);
  double seconds(clock::time_point t) const;

  std::string target_;
  fusion_params params_;
  setup_error_filter filter_;
  bool have_origin_ = false;
  clock::time_point origin_;         // epochs are seconds from here inside the filter
  std::deque<station_fix> pending_;  // sorted by epoch
  std::map<std::string, clock::time_point> last_arrived_;  // per station, its newest epoch
  std::map<std::string, station_fix> last_released_by_;    // per station, its last fix released
  std::map<std::string, clock::time_point> last_taken_;    // per station, its last fix used
  clock::time_point newest_{};
  bool have_released_ = false;
  clock::time_point last_released_{};
  std::int64_t seq_ = 0;
  fusion_counters counters_;
  pair_monitor monitor_;
};

}  // namespace gyrorts::service::fusion

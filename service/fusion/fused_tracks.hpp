// fused_tracks.hpp: the fused track of every target that several stations track (thread-safe).
#pragma once

#include "service/fix.hpp"
#include "service/fusion/target_fusion.hpp"

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace gyrorts::service::fusion {

struct track_stats {
  std::string target;
  fusion_counters counters;
  std::int64_t last_seq = 0;
};

// Takes every station's fixes (from any strand); keeps a track of each target it was made for.
class fused_tracks {
 public:
  fused_tracks(const std::vector<std::string>& targets, const fusion_params& params);

  bool fuses(const std::string& target) const { return tracks_.contains(target); }
  bool empty() const { return tracks_.empty(); }

  // A station's fix: what it releases (fused fixes, alerts). Fixes of other targets, and those
  // that may not feed a track (usable()), release nothing.
  fusion_output add(const fix& f);
  // What waited longer than the reorder window by `now`.
  fusion_output flush(clock::time_point now);

  std::vector<track_stats> stats() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, target_fusion, std::less<>> tracks_;
};

}  // namespace gyrorts::service::fusion

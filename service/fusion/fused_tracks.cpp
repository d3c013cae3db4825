// fused_tracks.cpp: one target_fusion per fused target behind one lock.
#include "service/fusion/fused_tracks.hpp"

namespace gyrorts::service::fusion {

fused_tracks::fused_tracks(const std::vector<std::string>& targets, const fusion_params& params) {
  for (const auto& t : targets) tracks_.try_emplace(t, t, params);
}

fusion_output fused_tracks::add(const fix& f) {
  const auto it = tracks_.find(f.target);
  if (it == tracks_.end() || !usable(f)) return {};
  std::lock_guard lock(mutex_);
  return it->second.add(station_fix_of(f));
}

fusion_output fused_tracks::flush(clock::time_point now) {
  fusion_output out;
  std::lock_guard lock(mutex_);
  for (auto& [target, track] : tracks_) {
    auto o = track.flush(now);
    for (auto& f : o.fixes) out.fixes.push_back(std::move(f));
    for (auto& a : o.alerts) out.alerts.push_back(std::move(a));
  }
  return out;
}

std::vector<track_stats> fused_tracks::stats() const {
  std::vector<track_stats> out;
  std::lock_guard lock(mutex_);
  for (const auto& [target, track] : tracks_)
    out.push_back({target, track.counters(), track.last_seq()});
  return out;
}

}  // namespace gyrorts::service::fusion

// truth.hpp: the ground truth of a scene over time: the station (moved by support advances, its
// circle orientation), the control points, the targets (fixed or shuttling) and the occlusions.
#pragma once

#include "drivers/sim/scene.hpp"
#include "drivers/sim/shuttle.hpp"
#include "drivers/sim/sim_clock.hpp"
#include "geo/types.hpp"

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gyrorts::sim {

// The station and the face from a moment on (until the next entry).
struct station_epoch {
  sim_time from{0};
  geo::grid_point position;     // the station mark
  double orientation = 0.0;     // rad, grid azimuth of the circle's zero (omega_true)
  geo::grid_point face_offset;  // how far the face (and what moves with it) has advanced
};

// A prism in the scene: a control point or a target.
struct prism {
  enum class kind { control_point, target };
  kind role = kind::target;
  point_params params;
  std::optional<shuttle> motion;
};

class truth_model {
 public:
  explicit truth_model(const scene& s);

  const std::vector<prism>& prisms() const { return prisms_; }
  std::optional<std::size_t> find(std::string_view id) const;

  const station_epoch& station_at(sim_time t) const;
  const std::vector<station_epoch>& station_history() const { return history_; }
  // The mark of a prism at t (fixed, or on its path, plus the face offset when it moves with it).
  geo::grid_point mark_at(std::size_t index, sim_time t) const;
  // The prism centre: the mark plus the reflector height.
  geo::grid_point prism_at(std::size_t index, sim_time t) const;
  // True when the line of sight from `from` to the prism centre crosses an occlusion zone.
  bool occluded(const geo::grid_point& from, const geo::grid_point& to, sim_time t) const;

  // A support advance at t: the station moves by `distance` along the scene's advance azimuth
  // (height by height_change), the circle turns by `rotation`; what moves with the face follows.
  const station_epoch& advance(sim_time t, double distance, double height_change, double rotation);
  // TMC_SetOrientation (or a reboot) at t: the circle's zero now points at grid azimuth omega.
  void set_orientation(sim_time t, double omega);

  void set_occlusions(std::vector<occlusion_params> zones) { occlusions_ = std::move(zones); }
  void set_advance(const advance_params& a) { advance_ = a; }
  const advance_params& advance_params_now() const { return advance_; }

  // GET /truth: {"t", "station": {...}, "control_points": [...], "targets": [...]}.
  nlohmann::json to_json(sim_time t, utc_time t_utc) const;

 private:
  station_epoch& open_epoch(sim_time t);

  std::vector<prism> prisms_;
  std::vector<station_epoch> history_;
  std::vector<occlusion_params> occlusions_;
  advance_params advance_;
};

// Shortest horizontal distance from point (n, e) to the segment a-b.
double distance_to_segment(double n, double e, const geo::grid_point& a, const geo::grid_point& b);

}  // namespace gyrorts::sim

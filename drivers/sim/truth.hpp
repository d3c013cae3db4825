// truth.hpp: the ground truth of a scene over time, one for all its stations: each station (moved
// by its support's advances, its circle orientation), the control points, the targets (fixed or
// shuttling) and the occlusions.
#pragma once

#include "drivers/sim/scene.hpp"
#include "drivers/sim/shuttle.hpp"
#include "drivers/sim/sim_clock.hpp"
#include "geo/types.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::sim {

// A station and its support from a moment on (until the next entry).
struct station_epoch {
  sim_time from{0};
  geo::grid_point position;     // the station mark
  double orientation = 0.0;     // rad, grid azimuth of the circle's zero (omega_true)
  geo::grid_point face_offset;  // how far its support (and what moves with it) has advanced
};

// A prism in the scene: a control point or a target.
struct prism {
  enum class kind { control_point, target };
  kind role = kind::target;
  point_params params;
  std::optional<shuttle> motion;
  std::size_t support = 0;  // the station whose advances move it (when it moves with the face)
};

// One station of the truth: its id, its history and how its support advances.
struct station_track {
  std::string id;
  std::vector<station_epoch> history;
  advance_params advance;
};

class truth_model {
 public:
  // Every station of stations_of(s). Throws std::invalid_argument when an `advances_with` names no
  // station (parse_scene refuses that first).
  explicit truth_model(const scene& s);

  const std::vector<prism>& prisms() const { return prisms_; }
  std::optional<std::size_t> find(std::string_view id) const;

  std::size_t station_count() const { return stations_.size(); }
  const std::string& station_id(std::size_t station) const { return stations_.at(station).id; }
  std::optional<std::size_t> find_station(std::string_view id) const;

  // Station `station` (the first when not given) at t, and its history.
  const station_epoch& station_at(sim_time t) const { return station_at(0, t); }
  const station_epoch& station_at(std::size_t station, sim_time t) const;
  const std::vector<station_epoch>& station_history(std::size_t station = 0) const {
    return stations_.at(station).history;
  }
  // The mark of a prism at t (fixed, or on its path, plus its support's advances when it moves
  // with the face).
  geo::grid_point mark_at(std::size_t index, sim_time t) const;
  // The prism centre: the mark plus the reflector height.
  geo::grid_point prism_at(std::size_t index, sim_time t) const;
  // True when the horizontal line of sight from `from` to `to` passes through an occlusion zone
  // (each where its support has moved it at t): the test of one station's line of sight.
  bool occluded(const geo::grid_point& from, const geo::grid_point& to, sim_time t) const;

  // A support advance of `station` at t: it moves by `distance` along its advance azimuth (height
  // by height_change), its circle turns by `rotation`; what moves with its support follows.
  const station_epoch& advance(std::size_t station, sim_time t, double distance,
                               double height_change, double rotation);
  const station_epoch& advance(sim_time t, double distance, double height_change, double rotation) {
    return advance(0, t, distance, height_change, rotation);
  }
  // A silent shift of `station` at t (its support slipped): the mark moves by (dn, de, dh), the
  // circle keeps its grid orientation, and nothing else moves.
  const station_epoch& shift(std::size_t station, sim_time t, double dn, double de, double dh);
  // TMC_SetOrientation (or a reboot) at t: the station's circle zero now points at grid azimuth
  // omega.
  void set_orientation(std::size_t station, sim_time t, double omega);
  void set_orientation(sim_time t, double omega) { set_orientation(0, t, omega); }

  // Throws std::invalid_argument when an `advances_with` names no station.
  void set_occlusions(std::vector<occlusion_params> zones);
  void set_advance(std::size_t station, const advance_params& a) {
    stations_.at(station).advance = a;
  }
  const advance_params& advance_params_now(std::size_t station = 0) const {
    return stations_.at(station).advance;
  }

  // {"id", "northing", "easting", "height", "orientation_rad"} of a station at t.
  nlohmann::json station_json(std::size_t station, sim_time t) const;
  // GET /truth: {"t", "station": the first, "stations": [every one], "control_points": [...],
  // "targets": [...]}.
  nlohmann::json to_json(sim_time t, utc_time t_utc) const;

 private:
  station_epoch& open_epoch(std::size_t station, sim_time t);
  std::size_t support_of(const std::string& advances_with) const;
  const geo::grid_point& offset_at(std::size_t station, sim_time t) const {
    return station_at(station, t).face_offset;
  }

  std::vector<prism> prisms_;
  std::vector<station_track> stations_;
  std::vector<occlusion_params> occlusions_;
  std::vector<std::size_t> occlusion_supports_;  // per occlusion: the station it advances with
};

// Shortest horizontal distance from point (n, e) to the segment a-b.
double distance_to_segment(double n, double e, const geo::grid_point& a, const geo::grid_point& b);

}  // namespace gyrorts::sim

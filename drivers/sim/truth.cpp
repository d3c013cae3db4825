// truth.cpp: the scene's ground truth over time and its JSON (GET /truth).
#include "drivers/sim/truth.hpp"

#include "geo/angles.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gyrorts::sim {

double distance_to_segment(double n, double e, const geo::grid_point& a, const geo::grid_point& b) {
  const double dn = b.northing - a.northing;
  const double de = b.easting - a.easting;
  const double len2 = dn * dn + de * de;
  double f = 0.0;
  if (len2 > 0.0) f = std::clamp(((n - a.northing) * dn + (e - a.easting) * de) / len2, 0.0, 1.0);
  return std::hypot(n - (a.northing + f * dn), e - (a.easting + f * de));
}

truth_model::truth_model(const scene& s) : occlusions_(s.occlusions), advance_(s.station.advance) {
  for (const auto& cp : s.control_points) {
    prisms_.push_back({prism::kind::control_point, cp, std::nullopt});
  }
  for (const auto& target : s.targets) {
    prism p{prism::kind::target, target, std::nullopt};
    if (target.path) p.motion.emplace(*target.path);
    prisms_.push_back(std::move(p));
  }
  history_.push_back({sim_time{std::numeric_limits<sim_time::rep>::min()},
                      s.station.position,
                      s.station.orientation,
                      {}});
}

std::optional<std::size_t> truth_model::find(std::string_view id) const {
  for (std::size_t i = 0; i < prisms_.size(); ++i) {
    if (prisms_[i].params.id == id) return i;
  }
  return std::nullopt;
}

const station_epoch& truth_model::station_at(sim_time t) const {
  const auto it =
      std::upper_bound(history_.begin(), history_.end(), t,
                       [](sim_time value, const station_epoch& e) { return value < e.from; });
  return it == history_.begin() ? history_.front() : *(it - 1);
}

geo::grid_point truth_model::mark_at(std::size_t index, sim_time t) const {
  const auto& p = prisms_.at(index);
  geo::grid_point mark = p.motion ? p.motion->position_at(to_seconds(t)) : *p.params.position;
  if (p.params.moves_with_face) {
    const auto& offset = station_at(t).face_offset;
    mark.northing += offset.northing;
    mark.easting += offset.easting;
    mark.height += offset.height;
  }
  return mark;
}

geo::grid_point truth_model::prism_at(std::size_t index, sim_time t) const {
  auto point = mark_at(index, t);
  point.height += prisms_.at(index).params.reflector_height;
  return point;
}

bool truth_model::occluded(const geo::grid_point& from, const geo::grid_point& to,
                           sim_time t) const {
  if (occlusions_.empty()) return false;
  const auto& offset = station_at(t).face_offset;
  for (const auto& zone : occlusions_) {
    double n = zone.northing, e = zone.easting;
    if (zone.moves_with_face) {
      n += offset.northing;
      e += offset.easting;
    }
    if (distance_to_segment(n, e, from, to) < zone.radius) return true;
  }
  return false;
}

station_epoch& truth_model::open_epoch(sim_time t) {
  station_epoch next = station_at(t);
  next.from = t;
  // Entries stay sorted; a change at the same instant as the last one replaces it.
  while (history_.size() > 1 && history_.back().from >= t) history_.pop_back();
  history_.push_back(next);
  return history_.back();
}

const station_epoch& truth_model::advance(sim_time t, double distance, double height_change,
                                          double rotation) {
  auto& e = open_epoch(t);
  const double dn = distance * std::cos(advance_.azimuth);
  const double de = distance * std::sin(advance_.azimuth);
  e.position.northing += dn;
  e.position.easting += de;
  e.position.height += height_change;
  e.face_offset.northing += dn;
  e.face_offset.easting += de;
  e.face_offset.height += height_change;
  e.orientation = geo::normalize_2pi(e.orientation + rotation);
  return e;
}

void truth_model::set_orientation(sim_time t, double omega) {
  open_epoch(t).orientation = geo::normalize_2pi(omega);
}

nlohmann::json truth_model::to_json(sim_time t, utc_time t_utc) const {
  const auto& s = station_at(t);
  nlohmann::json out;
  out["t"] = format_iso8601(t_utc);
  out["station"] = {{"northing", s.position.northing},
                    {"easting", s.position.easting},
                    {"height", s.position.height},
                    {"orientation_rad", s.orientation}};
  out["control_points"] = nlohmann::json::array();
  out["targets"] = nlohmann::json::array();
  for (std::size_t i = 0; i < prisms_.size(); ++i) {
    const auto mark = mark_at(i, t);
    nlohmann::json entry = {{"id", prisms_[i].params.id},
                            {"northing", mark.northing},
                            {"easting", mark.easting},
                            {"height", mark.height}};
    const bool cp = prisms_[i].role == prism::kind::control_point;
    out[cp ? "control_points" : "targets"].push_back(std::move(entry));
  }
  return out;
}

}  // namespace gyrorts::sim

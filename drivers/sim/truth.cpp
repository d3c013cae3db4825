// truth.cpp: the scene's ground truth over time and its JSON (GET /truth).
#include "drivers/sim/truth.hpp"

#include "geo/angles.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gyrorts::sim {

double distance_to_segment(double n, double e, const geo::grid_point& a, const geo::grid_point& b) {
  const double dn = b.northing - a.northing;
  const double de = b.easting - a.easting;
  const double len2 = dn * dn + de * de;
  double f = 0.0;
  if (len2 > 0.0) f = std::clamp(((n - a.northing) * dn + (e - a.easting) * de) / len2, 0.0, 1.0);
  return std::hypot(n - (a.northing + f * dn), e - (a.easting + f * de));
}

truth_model::truth_model(const scene& s) {
  for (const auto& st : stations_of(s)) {
    station_track track;
    track.id = st.station.id;
    track.advance = st.station.advance;
    station_epoch first;
    first.from = sim_time{std::numeric_limits<sim_time::rep>::min()};
    first.position = st.station.position;
    first.orientation = st.station.orientation;
    track.history.push_back(first);
    stations_.push_back(std::move(track));
  }
  const auto add = [&](prism::kind role, const point_params& params) {
    prism p;
    p.role = role;
    p.params = params;
    if (params.path) p.motion.emplace(*params.path);
    p.support = support_of(params.advances_with);
    prisms_.push_back(std::move(p));
  };
  for (const auto& cp : s.control_points) add(prism::kind::control_point, cp);
  for (const auto& target : s.targets) add(prism::kind::target, target);
  set_occlusions(s.occlusions);
}

std::size_t truth_model::support_of(const std::string& advances_with) const {
  if (advances_with.empty()) return 0;
  if (const auto i = find_station(advances_with)) return *i;
  throw std::invalid_argument("advances_with: no station \"" + advances_with + "\"");
}

void truth_model::set_occlusions(std::vector<occlusion_params> zones) {
  std::vector<std::size_t> supports;
  for (const auto& zone : zones) supports.push_back(support_of(zone.advances_with));
  occlusions_ = std::move(zones);
  occlusion_supports_ = std::move(supports);
}

std::optional<std::size_t> truth_model::find(std::string_view id) const {
  for (std::size_t i = 0; i < prisms_.size(); ++i) {
    if (prisms_[i].params.id == id) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> truth_model::find_station(std::string_view id) const {
  for (std::size_t i = 0; i < stations_.size(); ++i) {
    if (stations_[i].id == id) return i;
  }
  return std::nullopt;
}

const station_epoch& truth_model::station_at(std::size_t station, sim_time t) const {
  const auto& history = stations_.at(station).history;
  const auto it =
      std::upper_bound(history.begin(), history.end(), t,
                       [](sim_time value, const station_epoch& e) { return value < e.from; });
  return it == history.begin() ? history.front() : *(it - 1);
}

geo::grid_point truth_model::mark_at(std::size_t index, sim_time t) const {
  const auto& p = prisms_.at(index);
  geo::grid_point mark = p.motion ? p.motion->position_at(to_seconds(t)) : *p.params.position;
  if (p.params.moves_with_face) {
    const auto& offset = offset_at(p.support, t);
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
  for (std::size_t i = 0; i < occlusions_.size(); ++i) {
    const auto& zone = occlusions_[i];
    double n = zone.northing, e = zone.easting;
    if (zone.moves_with_face) {
      const auto& offset = offset_at(occlusion_supports_[i], t);
      n += offset.northing;
      e += offset.easting;
    }
    if (distance_to_segment(n, e, from, to) < zone.radius) return true;
  }
  return false;
}

station_epoch& truth_model::open_epoch(std::size_t station, sim_time t) {
  station_epoch next = station_at(station, t);
  next.from = t;
  // Entries stay sorted; a change at the same instant as the last one replaces it.
  auto& history = stations_.at(station).history;
  while (history.size() > 1 && history.back().from >= t) history.pop_back();
  history.push_back(next);
  return history.back();
}

const station_epoch& truth_model::advance(std::size_t station, sim_time t, double distance,
                                          double height_change, double rotation) {
  const double azimuth = stations_.at(station).advance.azimuth;
  auto& e = open_epoch(station, t);
  const double dn = distance * std::cos(azimuth);
  const double de = distance * std::sin(azimuth);
  e.position.northing += dn;
  e.position.easting += de;
  e.position.height += height_change;
  e.face_offset.northing += dn;
  e.face_offset.easting += de;
  e.face_offset.height += height_change;
  e.orientation = geo::normalize_2pi(e.orientation + rotation);
  return e;
}

const station_epoch& truth_model::shift(std::size_t station, sim_time t, double dn, double de,
                                        double dh) {
  auto& e = open_epoch(station, t);
  e.position.northing += dn;
  e.position.easting += de;
  e.position.height += dh;
  return e;
}

void truth_model::set_orientation(std::size_t station, sim_time t, double omega) {
  open_epoch(station, t).orientation = geo::normalize_2pi(omega);
}

nlohmann::json truth_model::station_json(std::size_t station, sim_time t) const {
  const auto& s = station_at(station, t);
  return {{"id", stations_.at(station).id},
          {"northing", s.position.northing},
          {"easting", s.position.easting},
          {"height", s.position.height},
          {"orientation_rad", s.orientation}};
}

nlohmann::json truth_model::to_json(sim_time t, utc_time t_utc) const {
  nlohmann::json out;
  out["t"] = format_iso8601(t_utc);
  out["station"] = station_json(0, t);
  out["stations"] = nlohmann::json::array();
  for (std::size_t i = 0; i < stations_.size(); ++i) out["stations"].push_back(station_json(i, t));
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

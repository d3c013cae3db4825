// scene.cpp: the scene loader: JSON (units as written in docs/simulator.md) to SI, validated.
#include "drivers/sim/scene.hpp"

#include "drivers/json/site.hpp"
#include "drivers/sim/scene_error.hpp"
#include "geo/angles.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace gyrorts::sim {
namespace {

constexpr double big = 1e9;
constexpr double mgon_to_rad = geo::pi / 200000.0;

double arcsec(const field_reader& r, std::string_view name, double fallback, double min,
              double max) {
  return geo::arcsec_to_rad(r.number(name, fallback, min, max));
}

double degrees(const field_reader& r, std::string_view name, double fallback, double min,
               double max) {
  return geo::deg_to_rad(r.number(name, fallback, min, max));
}

geo::grid_point read_point(const field_reader& r) {
  return {r.required_number("northing", -big, big), r.required_number("easting", -big, big),
          r.required_number("height", -1e5, 1e5)};
}

station_params read_station(const field_reader& r) {
  station_params s;
  s.id = r.required_string("id");
  s.position = read_point(r);
  s.instrument_height = r.number("instrument_height", 0.0, -10.0, 10.0);
  s.orientation = geo::normalize_2pi(degrees(r, "orientation_deg", 0.0, -360.0, 360.0));
  s.tilt_x = arcsec(r, "tilt_x_arcsec", 0.0, -36000.0, 36000.0);
  s.tilt_y = arcsec(r, "tilt_y_arcsec", 0.0, -36000.0, 36000.0);
  const auto a = r.object("advance");
  s.advance.distance = a.number("distance_m", 0.8, 0.0, 100.0);
  s.advance.azimuth = degrees(a, "azimuth_deg", 0.0, -360.0, 360.0);
  s.advance.height_change = a.number("height_change_m", 0.0, -10.0, 10.0);
  s.advance.tilt_sigma = arcsec(a, "tilt_sigma_arcsec", 0.0, 0.0, 36000.0);
  s.advance.rotation_sigma = arcsec(a, "rotation_sigma_arcsec", 0.0, 0.0, 36000.0);
  a.finish();
  r.finish();
  return s;
}

// The instrument block. Without `base` every field has the documented default; with one (a station
// of several inherits the scene's block) every field falls back to base's, the accuracy class and
// options to the profile's when the block changes the profile.
instrument_identity read_identity(const field_reader& r,
                                  const std::optional<instrument_identity>& base = std::nullopt) {
  instrument_identity i = base.value_or(instrument_identity{});
  const std::string profile = r.string("profile", to_string(i.profile));
  if (const auto p = profile_from_name(profile)) {
    i.profile = *p;
  } else {
    throw scene_error(r.key_of("profile"), "must be \"gyro-rts\", \"ts\" or \"tps1200\"");
  }
  const bool inherit_class = base && base->profile == i.profile;
  i.name = r.string("name", i.name);
  i.serial = r.integer("serial", i.serial, 0, 2147483647);
  i.release = r.integer("release", i.release, 0, 65535);
  i.version = r.integer("version", i.version, 0, 65535);
  i.subversion = r.integer("subversion", i.subversion, 0, 65535);
  i.firmware_release = r.integer("firmware_release", i.firmware_release, 0, 65535);
  i.firmware_version = r.integer("firmware_version", i.firmware_version, 0, 65535);
  i.firmware_subversion = r.integer("firmware_subversion", i.firmware_subversion, 0, 65535);
  i.device_class =
      r.integer("device_class",
                inherit_class ? base->device_class : profile_device_class(i.profile), 0, 65535);
  i.device_options = r.integer(
      "device_options", inherit_class ? base->device_options : profile_device_options(i.profile), 0,
      0xFFFFF);
  i.lock = r.boolean("lock", i.lock);
  i.internal_temperature = r.number("internal_temperature_c", i.internal_temperature, -50, 100);
  i.battery_percent = r.integer("battery_percent", i.battery_percent, 0, 100);
  r.finish();
  return i;
}

std::string list_of(const std::vector<std::string>& ids) {
  std::string out;
  for (const auto& id : ids) out += (out.empty() ? "" : ", ") + id;
  return out;
}

// `stations`: each entry the keys of `station` plus `instrument`, a partial block over the scene's
// (the serial defaults to the scene's plus the entry's index, so that no two are alike).
std::vector<scene_station> read_stations(const field_reader& r, const instrument_identity& base) {
  const auto& list = r.array("stations");
  if (list.empty()) throw scene_error(r.key_of("stations"), "needs at least one station");
  std::vector<scene_station> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = r.key_of("stations") + "/" + std::to_string(i);
    const field_reader entry(list[i], key);
    const auto block = entry.object("instrument");
    instrument_identity derived = base;
    derived.serial = base.serial + static_cast<std::int64_t>(i);
    if (derived.serial > 2147483647 && !block.has("serial")) {
      throw scene_error(key + "/instrument/serial",
                        "the scene's serial plus " + std::to_string(i) +
                            " is out of range: give this station its own");
    }
    scene_station st;
    st.identity = read_identity(block, derived);
    st.station = read_station(entry);
    for (std::size_t j = 0; j < out.size(); ++j) {
      if (out[j].station.id == st.station.id) {
        throw scene_error(key + "/id", "duplicate id \"" + st.station.id + "\" (stations/" +
                                           std::to_string(j) + " has it)");
      }
      if (out[j].identity.serial == st.identity.serial) {
        throw scene_error(key + "/instrument/serial",
                          "serial " + std::to_string(st.identity.serial) + " is stations/" +
                              std::to_string(j) + "'s too: each instrument needs its own");
      }
    }
    out.push_back(std::move(st));
  }
  return out;
}

// `advances_with`: a station of the scene, and only for what moves with the face.
std::string read_advances_with(const field_reader& r, bool moves_with_face,
                               const std::vector<std::string>& stations) {
  if (!r.has("advances_with")) return {};
  const std::string id = r.required_string("advances_with");
  if (!moves_with_face) {
    throw scene_error(r.key_of("advances_with"), "needs \"moves_with_face\": true");
  }
  if (std::find(stations.begin(), stations.end(), id) == stations.end()) {
    throw scene_error(r.key_of("advances_with"),
                      "no station \"" + id + "\" in the scene (" + list_of(stations) + ")");
  }
  return id;
}

gyro_params read_gyro(const field_reader& r) {
  gyro_params g;
  g.true_constant = arcsec(r, "true_constant_arcsec", 0.0, -36000.0, 36000.0);
  g.nominal_constant = arcsec(r, "nominal_constant_arcsec", 0.0, -36000.0, 36000.0);
  g.run_sigma = arcsec(r, "run_sigma_arcsec", 20.0, 0.0, 36000.0);
  g.reported_sigma =
      arcsec(r, "reported_sigma_arcsec", geo::rad_to_arcsec(g.run_sigma), 0.0, 36000.0);
  g.duration = r.number("duration_s", 300.0, 0.0, 86400.0);
  g.pointing_spread = degrees(r, "pointing_spread_deg", 1.0, 0.0, 180.0);
  r.finish();
  return g;
}

levelling_params read_levelling(const field_reader& r) {
  levelling_params l;
  l.duration = r.number("duration_s", 60.0, 0.0, 86400.0);
  l.range = degrees(r, "range_deg", 5.0, 0.0, 45.0);
  l.residual_sigma = arcsec(r, "residual_sigma_arcsec", 5.0, 0.0, 3600.0);
  r.finish();
  return l;
}

rts_params read_rts(const field_reader& r) {
  rts_params p;
  p.angle_sigma = arcsec(r, "angle_sigma_arcsec", 0.5, 0.0, 3600.0);
  p.distance_sigma_a = r.number("distance_sigma_mm", 0.6, 0.0, 1000.0) / 1000.0;
  p.distance_sigma_ppm = r.number("distance_sigma_ppm", 1.0, 0.0, 1000.0);
  p.angle_resolution = r.number("angle_resolution_mgon", 0.1, 0.0, 1000.0) * mgon_to_rad;
  p.distance_resolution = r.number("distance_resolution_mm", 0.1, 0.0, 1000.0) / 1000.0;
  p.coordinate_resolution = r.number("coordinate_resolution_mm", 1.0, 0.0, 1000.0) / 1000.0;
  p.max_rate_hz = r.number("max_rate_hz", 10.0, 0.01, 1000.0);
  p.latency = r.number("latency_ms", 20.0, 0.0, 10000.0) / 1000.0;
  p.tracking_skew = r.number("tracking_skew_ms", 0.0, -1000.0, 1000.0) / 1000.0;
  p.compensator_range = arcsec(r, "compensator_range_arcsec", 240.0, 0.0, 36000.0);
  p.edm_beam = r.number("edm_beam_mrad", 0.5, 0.0, 100.0) / 1000.0;
  p.max_range = r.number("max_range_m", 1000.0, 1.0, 100000.0);
  p.motor_speed = degrees(r, "motor_speed_deg_s", 45.0, 0.1, 1000.0);
  r.finish();
  return p;
}

atr_params read_atr(const field_reader& r) {
  atr_params a;
  a.fov = degrees(r, "fov_deg", 0.25, 0.0, 45.0);
  a.success_probability = r.number("success_probability", 1.0, 0.0, 1.0);
  a.false_multiple_probability = r.number("false_multiple_probability", 0.0, 0.0, 1.0);
  a.search_duration = r.number("search_s", 2.0, 0.0, 600.0);
  a.fine_adjust_duration = r.number("fine_adjust_s", 0.3, 0.0, 600.0);
  a.max_angular_speed = degrees(r, "max_angular_speed_deg_s", 10.0, 0.0, 1000.0);
  a.prediction_duration = r.number("prediction_s", 0.5, 0.0, 60.0);
  r.finish();
  return a;
}

power_search_params read_power_search(const field_reader& r) {
  power_search_params p;
  p.fov_v = degrees(r, "fov_v_deg", 20.0, 0.0, 90.0);
  p.success_probability = r.number("success_probability", 1.0, 0.0, 1.0);
  p.duration = r.number("duration_s", 4.0, 0.0, 600.0);
  r.finish();
  return p;
}

path_params read_path(const field_reader& r) {
  path_params p;
  const auto& points = r.array("points");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const field_reader point(points[i], r.key_of("points") + "/" + std::to_string(i));
    p.points.push_back(read_point(point));
    point.finish();
  }
  if (p.points.size() < 2) throw scene_error(r.key_of("points"), "needs at least two points");
  p.speed = r.required_number("speed_mps", 1e-6, 100.0);
  p.accel = r.number("accel_mps2", 0.0, 0.0, 100.0);
  p.dwell = r.number("dwell_s", 0.0, 0.0, 86400.0);
  p.start = r.number("start_m", 0.0, 0.0, 1e7);
  r.finish();
  return p;
}

point_params read_point_entry(const field_reader& r, bool allow_path,
                              const std::vector<std::string>& stations) {
  point_params p;
  p.id = r.required_string("id");
  p.prism_constant = r.number("prism_constant", 0.0, -1.0, 1.0);
  p.reflector_height = r.number("reflector_height", 0.0, -100.0, 100.0);
  p.moves_with_face = r.boolean("moves_with_face", false);
  p.advances_with = read_advances_with(r, p.moves_with_face, stations);
  if (allow_path && r.has("path")) {
    if (r.has("northing") || r.has("easting") || r.has("height")) {
      throw scene_error(r.key_of("path"), "give either a path or northing/easting/height");
    }
    p.path = read_path(r.object("path"));
  } else {
    p.position = read_point(r);
  }
  r.finish();
  return p;
}

std::vector<point_params> read_points(const field_reader& r, std::string_view name, bool allow_path,
                                      std::set<std::string>& ids,
                                      const std::vector<std::string>& stations) {
  std::vector<point_params> out;
  const auto& list = r.array(name);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = r.key_of(name) + "/" + std::to_string(i);
    out.push_back(read_point_entry(field_reader(list[i], key), allow_path, stations));
    if (!ids.insert(out.back().id).second) {
      throw scene_error(key + "/id", "duplicate id \"" + out.back().id + "\"");
    }
  }
  if (allow_path && out.empty()) throw scene_error(r.key_of(name), "needs at least one target");
  return out;
}

std::vector<occlusion_params> read_occlusions(const field_reader& r,
                                              const std::vector<std::string>& stations) {
  std::vector<occlusion_params> out;
  const auto& list = r.array("occlusions");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const field_reader o(list[i], r.key_of("occlusions") + "/" + std::to_string(i));
    occlusion_params z;
    z.id = o.required_string("id");
    z.northing = o.required_number("northing", -big, big);
    z.easting = o.required_number("easting", -big, big);
    z.radius = o.required_number("radius_m", 0.0, 1000.0);
    z.moves_with_face = o.boolean("moves_with_face", false);
    z.advances_with = read_advances_with(o, z.moves_with_face, stations);
    o.finish();
    out.push_back(std::move(z));
  }
  return out;
}

}  // namespace

scene parse_scene(const nlohmann::json& document) {
  const field_reader r(document, "");
  scene s;
  s.name = r.string("name", "scene");
  (void)r.string("description", "");
  s.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0, 9007199254740991LL));
  s.time_scale = r.number("time_scale", 1.0, 1e-3, 1e6);
  s.site = drivers::read_site(r.object("site"));
  s.identity = read_identity(r.object("instrument"));
  if (r.has("stations")) {
    if (r.has("station")) {
      throw scene_error(r.key_of("stations"), "give either station or stations, not both");
    }
    s.stations = read_stations(r, s.identity);
  } else {
    s.stations.push_back({read_station(r.object("station")), s.identity});
  }
  s.station = s.stations.front().station;
  s.identity = s.stations.front().identity;
  std::vector<std::string> station_ids;
  for (const auto& st : s.stations) station_ids.push_back(st.station.id);
  s.gyro = read_gyro(r.object("gyro"));
  s.levelling = read_levelling(r.object("levelling"));
  s.rts = read_rts(r.object("rts"));
  s.atr = read_atr(r.object("atr"));
  s.power_search = read_power_search(r.object("power_search"));
  std::set<std::string> ids;
  s.control_points = read_points(r, "control_points", false, ids, station_ids);
  s.targets = read_points(r, "targets", true, ids, station_ids);
  s.occlusions = read_occlusions(r, station_ids);
  r.finish();
  return s;
}

std::vector<scene_station> stations_of(const scene& s) {
  if (!s.stations.empty()) return s.stations;
  return {{s.station, s.identity}};
}

scene station_view(const scene& s, std::size_t index) {
  scene view = s;
  const auto all = stations_of(s);
  view.station = all.at(index).station;
  view.identity = all.at(index).identity;
  return view;
}

std::uint64_t station_seed(std::uint64_t seed, std::size_t index) {
  // Golden-ratio steps (as splitmix64's): index 0 keeps the scene's seed.
  return seed + static_cast<std::uint64_t>(index) * 0x9e3779b97f4a7c15ULL;
}

nlohmann::json read_scene_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw scene_error("/", "cannot read the scene file " + path);
  std::stringstream text;
  text << in.rdbuf();
  auto document = nlohmann::json::parse(text.str(), nullptr, false);
  if (document.is_discarded()) throw scene_error("/", path + " is not valid JSON");
  return document;
}

scene load_scene(const std::string& path) {
  return parse_scene(read_scene_json(path));
}

bool is_runtime_section(std::string_view name) {
  static constexpr std::array<std::string_view, 8> sections = {
      "time_scale", "gyro", "levelling", "rts", "atr", "power_search", "occlusions", "instrument"};
  for (const auto s : sections) {
    if (s == name) return true;
  }
  return false;
}

}  // namespace gyrorts::sim

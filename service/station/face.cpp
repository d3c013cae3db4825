// face.cpp: moved corridors, the advance and creep between two set-ups, and their JSON in set-ups.
#include "service/station/face.hpp"

#include <cmath>
#include <numbers>

namespace gyrorts::service {

bool same_region(const target_region& a, const target_region& b) {
  return a.from_northing == b.from_northing && a.from_easting == b.from_easting &&
         a.to_northing == b.to_northing && a.to_easting == b.to_easting &&
         a.half_width == b.half_width && a.min_height == b.min_height &&
         a.max_height == b.max_height && a.follows == b.follows;
}

target_region moved_region(const corridor_anchor& anchor, double station_northing,
                           double station_easting) {
  target_region r = anchor.reference;
  const double dn = station_northing - anchor.northing;
  const double de = station_easting - anchor.easting;
  r.from_northing += dn;
  r.to_northing += dn;
  r.from_easting += de;
  r.to_easting += de;
  return r;
}

double face_azimuth(const target_region& r) {
  return std::atan2(r.to_easting - r.from_easting, r.to_northing - r.from_northing);
}

advance_figures split_displacement(const setup_record& from, const setup_record& to, double azimuth,
                                   bool moved) {
  advance_figures a;
  a.previous_setup = from.id;
  a.moved = moved;
  a.face_azimuth = azimuth;
  a.d_northing = to.northing - from.northing;
  a.d_easting = to.easting - from.easting;
  a.d_height = to.height - from.height;
  // Along the face (u) and across it, to the right (w = u turned clockwise by 90 degrees).
  const double un = std::cos(azimuth), ue = std::sin(azimuth);
  const double wn = -ue, we = un;
  a.creep = a.d_northing * un + a.d_easting * ue;
  a.advance = a.d_northing * wn + a.d_easting * we;
  // Covariance of the displacement: the sum of the two set-ups' (northing, easting) blocks.
  const auto c = [&](std::size_t i) {
    return from.covariance[i] + to.covariance[i];
  };
  const double cnn = c(0), cne = c(1), cee = c(5);
  const auto project = [&](double pn, double pe) {
    return std::sqrt(std::max(0.0, pn * pn * cnn + 2.0 * pn * pe * cne + pe * pe * cee));
  };
  a.sigma_creep = project(un, ue);
  a.sigma_advance = project(wn, we);
  return a;
}

nlohmann::json advance_to_json(const advance_figures& a) {
  return {{"previous_setup", a.previous_setup},
          {"moved", a.moved},
          {"d_northing", a.d_northing},
          {"d_easting", a.d_easting},
          {"d_height", a.d_height},
          {"face_azimuth_deg", a.face_azimuth * 180.0 / std::numbers::pi},
          {"advance", a.advance},
          {"creep", a.creep},
          {"sigma_advance", a.sigma_advance},
          {"sigma_creep", a.sigma_creep}};
}

namespace {

nlohmann::json face_of(const setup_record& s) {
  if (s.face_json.empty()) return nlohmann::json::object();
  auto j = nlohmann::json::parse(s.face_json, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return nlohmann::json::object();
  return j;
}

double num(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : 0.0;
}

}  // namespace

std::optional<advance_figures> advance_of(const setup_record& s) {
  const auto face = face_of(s);
  const auto it = face.find("advance");
  if (it == face.end() || !it->is_object()) return std::nullopt;
  const auto& j = *it;
  advance_figures a;
  a.previous_setup = j.value("previous_setup", std::int64_t{0});
  a.moved = j.value("moved", false);
  a.d_northing = num(j, "d_northing");
  a.d_easting = num(j, "d_easting");
  a.d_height = num(j, "d_height");
  a.face_azimuth = num(j, "face_azimuth_deg") * std::numbers::pi / 180.0;
  a.advance = num(j, "advance");
  a.creep = num(j, "creep");
  a.sigma_advance = num(j, "sigma_advance");
  a.sigma_creep = num(j, "sigma_creep");
  return a;
}

nlohmann::json region_to_json(const target_region& r) {
  return {{"from_northing", r.from_northing}, {"from_easting", r.from_easting},
          {"to_northing", r.to_northing},     {"to_easting", r.to_easting},
          {"half_width", r.half_width},       {"min_height", r.min_height},
          {"max_height", r.max_height},       {"follows", r.follows}};
}

namespace {

target_region region_of(const nlohmann::json& ref) {
  target_region r;
  r.from_northing = num(ref, "from_northing");
  r.from_easting = num(ref, "from_easting");
  r.to_northing = num(ref, "to_northing");
  r.to_easting = num(ref, "to_easting");
  r.half_width = num(ref, "half_width");
  r.min_height = num(ref, "min_height");
  r.max_height = num(ref, "max_height");
  r.follows = ref.value("follows", std::string("station"));
  return r;
}

}  // namespace

std::map<std::string, corridor_anchor> anchors_of(const setup_record& s) {
  std::map<std::string, corridor_anchor> out;
  const auto face = face_of(s);
  const auto it = face.find("corridors");
  if (it == face.end() || !it->is_array()) return out;
  for (const auto& c : *it) {
    if (!c.is_object() || !c.contains("target") || !c["target"].is_string()) continue;
    const auto at = c.value("anchor", nlohmann::json::object());
    corridor_anchor a;
    a.reference = region_of(c.value("reference", nlohmann::json::object()));
    a.configured = c.contains("configured") && c["configured"].is_object()
                       ? region_of(c["configured"])
                       : a.reference;
    a.northing = num(at, "northing");
    a.easting = num(at, "easting");
    out[c["target"].get<std::string>()] = a;
  }
  return out;
}

nlohmann::json anchors_to_json(const std::map<std::string, corridor_anchor>& anchors) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [id, a] : anchors)
    out.push_back({{"target", id},
                   {"reference", region_to_json(a.reference)},
                   {"configured", region_to_json(a.configured)},
                   {"anchor", {{"northing", a.northing}, {"easting", a.easting}}}});
  return out;
}

std::string with_corridors(const std::string& face_json,
                           const std::map<std::string, corridor_anchor>& anchors) {
  setup_record s;
  s.face_json = face_json;
  auto face = face_of(s);
  face["revision"] = face_revision(s) + 1;
  face["corridors"] = anchors_to_json(anchors);
  return face.dump();
}

int face_revision(const setup_record& s) {
  const auto face = face_of(s);
  const auto it = face.find("revision");
  return it != face.end() && it->is_number_integer() ? it->get<int>() : 0;
}

}  // namespace gyrorts::service

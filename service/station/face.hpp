// face.hpp: corridors that follow the station's set-ups; advance and creep between two set-ups.
#pragma once

#include "service/config/config.hpp"
#include "service/setup_record.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>

namespace gyrorts::service {

// Where a target's corridor was given (the configuration or a PUT of the targets), and the
// station's set-up position (horizontal) when it was: the corridor now is the reference moved by
// the station's displacement since then (docs/configuration.md, "Corridors that follow the face").
struct corridor_anchor {
  target_region reference;
  double northing = 0.0, easting = 0.0;
  // The configuration's corridor the reference stands for (the reference itself unless a PUT
  // gave it): after a restart a PUT's corridor stays in force while the configuration is unchanged.
  target_region configured;
};

// The same corridor (every field equal): a stored anchor is only taken back for the corridor it
// was made for.
bool same_region(const target_region& a, const target_region& b);
// The reference moved by (station - anchor) in northing and easting; the height band stays.
target_region moved_region(const corridor_anchor& anchor, double station_northing,
                           double station_easting);
// Grid azimuth (rad) of the corridor line from `from` to `to`: the face line.
double face_azimuth(const target_region& region);

// The station's horizontal displacement from one set-up to the next, split along the face line
// (creep, positive towards the corridor's `to` end) and across it (advance, positive to the right
// of the line looking from `from` to `to`), with sigmas from the two set-ups' covariances (taken
// as independent).
struct advance_figures {
  std::int64_t previous_setup = 0;
  bool moved = false;  // a support move (the station's "moved") came between the two set-ups
  double d_northing = 0.0, d_easting = 0.0, d_height = 0.0;
  double face_azimuth = 0.0;  // rad
  double advance = 0.0, creep = 0.0;
  double sigma_advance = 0.0, sigma_creep = 0.0;
};
advance_figures split_displacement(const setup_record& from, const setup_record& to,
                                   double face_azimuth_rad, bool moved);

// setup_record::face_json: {"advance": {...} | absent, "corridors": [{"target", "reference":
// {region}, "anchor": {"northing", "easting"}}]}.
nlohmann::json advance_to_json(const advance_figures& a);
std::optional<advance_figures> advance_of(const setup_record& s);
nlohmann::json region_to_json(const target_region& r);
std::map<std::string, corridor_anchor> anchors_of(const setup_record& s);
nlohmann::json anchors_to_json(const std::map<std::string, corridor_anchor>& anchors);
// The set-up's face JSON with its corridors given again (a PUT at that set-up) and its "revision"
// one up; the revision (0 when absent) tells the later of two stored copies of one set-up.
std::string with_corridors(const std::string& face_json,
                           const std::map<std::string, corridor_anchor>& anchors);
int face_revision(const setup_record& s);

}  // namespace gyrorts::service

// scene.hpp: the simulator's scene: site, one or several stations (each its own instrument), gyro,
// RTS, ATR, and what they all see: control points, targets, occlusions (SI units internally; the
// JSON spelling and its units are in docs/simulator.md).
#pragma once

#include "drivers/json/site.hpp"
#include "drivers/sim/profile.hpp"
#include "geo/types.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::sim {

// The site block: the one reader and its limits are the service configuration's too.
using site_params = drivers::site_config;

// How one support advance moves the station (and everything that moves with the face).
struct advance_params {
  double distance = 0.8;        // m
  double azimuth = 0.0;         // rad, grid azimuth of the advance direction
  double height_change = 0.0;   // m
  double tilt_sigma = 0.0;      // rad, sigma of each tilt component after the move
  double rotation_sigma = 0.0;  // rad, sigma of the circle's rotation by the move
};

struct station_params {
  std::string id;
  geo::grid_point position;        // the station mark, true
  double instrument_height = 0.0;  // m, mark to trunnion axis
  double orientation = 0.0;        // rad, grid azimuth of the circle's zero at power-on
  double tilt_x = 0.0;             // rad, standing-axis tilt towards circle reading 0
  double tilt_y = 0.0;             // rad, towards circle reading pi/2
  advance_params advance;
};

struct instrument_identity {
  instrument_profile profile = instrument_profile::gyro_rts;  // which RPCs it answers
  std::string name = "GYRORTS-SIM TS60G";
  std::int64_t serial = 1000001;
  std::int64_t release = 1, version = 0, subversion = 0;  // COM_GetSWVersion: the GeoCOM release
  // CSV_GetSWVersion: the firmware; CSV_GetDeviceConfig: accuracy class and fitted options (the
  // defaults depend on the profile: drivers/sim/profile.hpp).
  std::int64_t firmware_release = 1, firmware_version = 0, firmware_subversion = 0;
  std::int64_t device_class = 0;
  std::int64_t device_options = 0;
  bool lock = true;                    // the ATR lock option; without it the lock RPCs answer 3081
  double internal_temperature = 24.5;  // deg C
  std::int64_t battery_percent = 87;
};

struct gyro_params {
  double true_constant = 0.0;     // rad: the gyro's true constant Delta (gyro + Delta = true)
  double nominal_constant = 0.0;  // rad: the certificate's value a service config should assume
  double run_sigma = 0.0;         // rad: the true random scatter of one north seek
  double reported_sigma = 0.0;    // rad: the sigma the gyro reports with its result
  double duration = 300.0;        // s of scene time (divided by time_scale)
  double pointing_spread = 0.0;   // rad: the telescope stops this far (uniform) from gyro north
};

struct levelling_params {
  double duration = 60.0;       // s of scene time
  double range = 0.0;           // rad: the largest tilt the device can take out
  double residual_sigma = 0.0;  // rad: sigma of each tilt component once level
};

struct rts_params {
  double angle_sigma = 0.0;            // rad
  double distance_sigma_a = 0.0;       // m
  double distance_sigma_ppm = 0.0;     // 1e-6 of the distance
  double angle_resolution = 0.0;       // rad, 0 = no rounding
  double distance_resolution = 0.0;    // m, 0 = no rounding
  double coordinate_resolution = 0.0;  // m, TMC_GetCoordinate output
  double max_rate_hz = 10.0;           // distance measurements per second at most
  double latency = 0.02;               // s from measurement epoch to reply
  double tracking_skew = 0.0;          // s: in tracking, the distance epoch precedes the angles'
  double compensator_range = 0.0;      // rad
  double edm_beam = 0.0;               // rad: half-width of the EDM beam (no ATR)
  double max_range = 1000.0;           // m
  double motor_speed = 0.0;            // rad/s of the telescope's motors
};

struct atr_params {
  double fov = 0.0;                         // rad, half-width of the ATR field of view
  double success_probability = 1.0;         // a visible prism in the window is found
  double false_multiple_probability = 0.0;  // a found prism is reported as 8711 anyway
  double search_duration = 2.0;             // s (AUT_Search)
  double fine_adjust_duration = 0.3;        // s (AUT_FineAdjust, AUT_LockIn)
  double max_angular_speed = 0.0;           // rad/s the lock can follow
  double prediction_duration = 0.5;         // s of MOT lock status 2 after a loss
};

struct power_search_params {
  double fov_v = 0.0;  // rad, half-height of the PowerSearch fan
  double success_probability = 1.0;
  double duration = 4.0;  // s for a full window sweep
};

// The shuttle: back and forth along a polyline with a trapezoidal speed profile and a dwell at
// each end.
struct path_params {
  std::vector<geo::grid_point> points;
  double speed = 0.15;  // m/s, cruise
  double accel = 0.0;   // m/s^2, 0 = instant
  double dwell = 0.0;   // s at each end
  double start = 0.0;   // m along the path at boot, moving towards the last point
};

struct point_params {
  std::string id;
  double prism_constant = 0.0;    // m, the correction TMC_SetPrismCorr must be set to
  double reflector_height = 0.0;  // m, prism centre above the mark
  bool moves_with_face = false;
  std::string advances_with;                // the station whose advances move it ("": the first)
  std::optional<geo::grid_point> position;  // fixed mark, or
  std::optional<path_params> path;          // a moving mark
};

// A vertical cylinder that hides every prism whose line of sight passes through it.
struct occlusion_params {
  std::string id;
  double northing = 0.0, easting = 0.0, radius = 0.0;
  bool moves_with_face = false;
  std::string advances_with;  // the station whose advances move it ("": the first)
};

// One station of a scene with the instrument standing on it.
struct scene_station {
  station_params station;
  instrument_identity identity;
};

struct scene {
  std::string name;
  std::uint64_t seed = 1;
  double time_scale = 1.0;
  site_params site;
  // The station an engine plays, and its instrument: a parsed scene's first station; a scene as one
  // station sees it (station_view) that station.
  station_params station;
  instrument_identity identity;
  // Every station of the scene in order (parse_scene fills it, from `stations` or from `station`);
  // empty in a scene built in code: then `station` with `identity` is the only one.
  std::vector<scene_station> stations;
  gyro_params gyro;
  levelling_params levelling;
  rts_params rts;
  atr_params atr;
  power_search_params power_search;
  std::vector<point_params> control_points;
  std::vector<point_params> targets;
  std::vector<occlusion_params> occlusions;
};

// The scene's stations: `stations`, or `station` with `identity` when that is empty.
std::vector<scene_station> stations_of(const scene& s);
// The scene as station `index` of stations_of(s) sees it: `station` and `identity` are its own.
scene station_view(const scene& s, std::size_t index);
// The seed of station `index`'s random generator: the scene's for the first station, derived for
// the others (so that two stations of one scene draw different noise).
std::uint64_t station_seed(std::uint64_t seed, std::size_t index);

// Validates and converts a scene document. Throws scene_error naming the key on any problem.
scene parse_scene(const nlohmann::json& document);
// Reads the file and parses it. Throws scene_error ("/" for unreadable or non-JSON files).
scene load_scene(const std::string& path);
nlohmann::json read_scene_json(const std::string& path);

// The sections POST /params may change while running.
bool is_runtime_section(std::string_view name);

}  // namespace gyrorts::sim

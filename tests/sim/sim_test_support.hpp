// sim_test_support.hpp: a compact test scene and helpers to drive the engine with typed requests.
#pragma once

#include "drivers/geocom/codec.hpp"
#include "drivers/geocom/typed_reply.hpp"
#include "drivers/sim/engine.hpp"
#include "drivers/sim/scene.hpp"
#include "geo/angles.hpp"
#include "geo/crs.hpp"
#include "geo/orientation.hpp"
#include "geo/reductions.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <string>

namespace gyrorts::sim::test {

inline std::string shipped_scene(const std::string& name) {
  return std::string(GYRORTS_SOURCE_DIR) + "/config/scenes/" + name;
}

// A small site in the CGCS2000 zone CM 117E: a station, one control point, two static targets 40 m
// (azimuth 30 deg) and 80 m (31 deg) away, a mover on a 30 m path, one occluding leg.
inline nlohmann::json base_scene() {
  return nlohmann::json::parse(R"({
    "name": "unit", "seed": 7, "time_scale": 1000,
    "site": {"crs": "EPSG:4548", "lat": 39.5, "lon": 116.8, "mean_height": -480.0},
    "station": {"id": "st-1", "northing": 4374000.0, "easting": 482800.0, "height": -468.0,
                "instrument_height": 0.2, "orientation_deg": 10.0,
                "tilt_x_arcsec": 900, "tilt_y_arcsec": 300,
                "advance": {"distance_m": 0.8, "azimuth_deg": 120.0, "tilt_sigma_arcsec": 600,
                            "rotation_sigma_arcsec": 120}},
    "gyro": {"true_constant_arcsec": 100.0, "nominal_constant_arcsec": 90.0,
             "run_sigma_arcsec": 20.0, "reported_sigma_arcsec": 25.0, "duration_s": 300},
    "levelling": {"duration_s": 60, "range_deg": 3.0, "residual_sigma_arcsec": 5.0},
    "rts": {"angle_sigma_arcsec": 0.5, "distance_sigma_mm": 0.6, "distance_sigma_ppm": 1.0,
            "angle_resolution_mgon": 0.1, "distance_resolution_mm": 0.1,
            "coordinate_resolution_mm": 1.0, "max_rate_hz": 10, "latency_ms": 20,
            "tracking_skew_ms": 15, "compensator_range_arcsec": 240},
    "atr": {"fov_deg": 0.25, "success_probability": 1.0, "false_multiple_probability": 0.0,
            "search_s": 2.0, "fine_adjust_s": 0.3, "max_angular_speed_deg_s": 10.0,
            "prediction_s": 0.5},
    "power_search": {"fov_v_deg": 20.0, "success_probability": 1.0, "duration_s": 4.0},
    "control_points": [
      {"id": "CP", "northing": 4373980.0, "easting": 482790.0, "height": -469.0}],
    "targets": [
      {"id": "T1", "northing": 4374034.641, "easting": 482820.0, "height": -467.5,
       "reflector_height": 0.1},
      {"id": "T2", "northing": 4374068.5728, "easting": 482841.2029, "height": -467.0,
       "prism_constant": 0.0175},
      {"id": "mover", "reflector_height": 1.0, "moves_with_face": true,
       "path": {"points": [{"northing": 4374000.0, "easting": 482830.0, "height": -470.0},
                           {"northing": 4374030.0, "easting": 482830.0, "height": -470.0}],
                "speed_mps": 1.0, "dwell_s": 2.0}}],
    "occlusions": [{"id": "leg", "northing": 4374015.0, "easting": 482815.0, "radius_m": 0.2}]
  })");
}

inline scene base() {
  return parse_scene(base_scene());
}

// The base scene with two stations: st-1 (the base's station) and st-2 60 m east of it (level,
// its own orientation and advance), and a second leg, "leg-2", halfway from st-2 to T2: it hides
// T2 from st-2 and from st-2 only (the base's "leg" hides the mover from st-1 only).
inline nlohmann::json two_station_scene() {
  auto doc = base_scene();
  auto first = doc["station"];
  doc.erase("station");
  auto second = nlohmann::json::parse(R"({
    "id": "st-2", "northing": 4374000.0, "easting": 482860.0, "height": -468.5,
    "instrument_height": 0.3, "orientation_deg": 250.0,
    "advance": {"distance_m": 0.6, "azimuth_deg": 120.0}})");
  doc["stations"] = nlohmann::json::array({first, second});
  doc["occlusions"].push_back(
      {{"id", "leg-2"}, {"northing", 4374034.2864}, {"easting", 482850.60145}, {"radius_m", 0.2}});
  return doc;
}

template <class... Ts>
geocom::request req(std::uint32_t rpc, const Ts&... values) {
  return geocom::make_request(rpc, values...);
}

inline double real(const geocom::reply& r, std::size_t i) {
  return *geocom::decode_double(r.params.at(i));
}
inline std::int64_t integer(const geocom::reply& r, std::size_t i) {
  return *geocom::decode_long(r.params.at(i));
}

inline sim_time at(double seconds) {
  return from_seconds(seconds);
}

// The true sight computed in the test from the grid truth with geo's inverse reductions, and the
// scale factor and convergence from an independent geo::crs.
struct expected_sight {
  double hz = 0.0, v = 0.0, slope = 0.0;
};

inline geo::reduction_params reduction_for(const scene& s, const geo::grid_point& station) {
  const auto crs = geo::crs::from_definition(s.site.crs);
  const auto ll = crs.inverse(station.northing, station.easting);
  geo::reduction_params p;
  p.refraction_k = s.site.refraction_k;
  p.earth_radius = s.site.earth_radius;
  p.mean_height = s.site.mean_height;
  p.grid_scale = crs.factors(ll.lat_deg, ll.lon_deg).scale_factor;
  return p;
}

inline double convergence_for(const scene& s, const geo::grid_point& station) {
  const auto crs = geo::crs::from_definition(s.site.crs);
  const auto ll = crs.inverse(station.northing, station.easting);
  return crs.factors(ll.lat_deg, ll.lon_deg).convergence;
}

inline expected_sight expect_sight(const scene& s, const geo::grid_point& station, double omega,
                                   const geo::grid_point& mark, double reflector_height) {
  const double dn = mark.northing - station.northing, de = mark.easting - station.easting;
  const auto sz = geo::slope_and_zenith_from_grid(std::hypot(dn, de), mark.height - station.height,
                                                  s.station.instrument_height, reflector_height,
                                                  reduction_for(s, station));
  return {geo::normalize_2pi(std::atan2(de, dn) - omega), sz.zenith, sz.slope};
}

struct sample_stats {
  double mean = 0.0, sd = 0.0;
  std::size_t n = 0;
};

template <class Range>
sample_stats stats_of(const Range& values) {
  sample_stats s;
  for (double v : values) {
    s.mean += v;
    ++s.n;
  }
  s.mean /= static_cast<double>(s.n);
  for (double v : values) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(s.n - 1));
  return s;
}

}  // namespace gyrorts::sim::test

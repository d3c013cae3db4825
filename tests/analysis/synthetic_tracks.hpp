// synthetic_tracks.hpp: tracks with a known truth for the analysis tests: a static prism seen
// through an orientation error (the paper's case) and a shearer shuttling along a bent face.
#pragma once

#include "service/fix.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace gyrorts::testing {

struct static_track {
  geo::grid_point truth, control;
  std::vector<geo::grid_point> positions;
};

// The paper's 508-1 and BS1; each fix rotated about the control point by `orientation_arcsec`
// (+-2" per fix) with 1 mm of noise per axis, rounded to the RTS's 1 mm resolution.
inline static_track make_static_track(std::size_t n, double orientation_arcsec,
                                      std::uint32_t seed) {
  static_track t;
  t.truth = {3787643.1585, 513256.2818, 34.612};
  t.control = {3787650.0, 513180.0, 34.612};
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.001), wobble(0.0, 2.0);
  const double rn = t.truth.northing - t.control.northing, re = t.truth.easting - t.control.easting;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = (orientation_arcsec + wobble(rng)) / 206264.80624709636;
    const double n_ = t.control.northing + rn * std::cos(a) - re * std::sin(a) + noise(rng);
    const double e_ = t.control.easting + rn * std::sin(a) + re * std::cos(a) + noise(rng);
    const double h_ = t.truth.height + noise(rng);
    t.positions.push_back({std::round(n_ * 1000.0) / 1000.0, std::round(e_ * 1000.0) / 1000.0,
                           std::round(h_ * 1000.0) / 1000.0});
  }
  return t;
}

// A face from `origin` along `azimuth`; a point at chainage c (m along it) and offset o (m to its
// right, towards azimuth + 90 deg).
struct face_geometry {
  geo::grid_point origin{4374001.73, 482801.0, -470.0};
  double azimuth = 30.0 * std::numbers::pi / 180.0;
  double length = 100.0;
  double bend = 0.05;  // m: the offset is bend * cos(2 pi c / length)
  geo::grid_point at(double c, double o) const {
    return {origin.northing + c * std::cos(azimuth) - o * std::sin(azimuth),
            origin.easting + c * std::sin(azimuth) + o * std::cos(azimuth), origin.height};
  }
  double offset(double c) const { return bend * std::cos(2.0 * std::numbers::pi * c / length); }
};

// Appends a fix at chainage c (on the bent line) `dt` after the previous one.
struct track_builder {
  face_geometry face;
  std::string station = "an-st-1", target = "an-shearer-1";
  service::clock::time_point t = service::clock::time_point(std::chrono::seconds(1'700'000'000));
  std::chrono::milliseconds dt{500};
  std::vector<service::fix> fixes;
  std::vector<double> chainage;  // of each fix
  std::int64_t seq = 0;

  void add(double c, std::uint32_t quality = service::quality_ok,
           std::optional<geo::grid_point> where = std::nullopt) {
    service::fix f;
    f.station = station;
    f.target = target;
    f.setup_id = 1;
    f.seq = ++seq;
    f.measured_at = t;
    f.received_at = t;
    f.position = where ? *where : face.at(c, face.offset(c));
    f.smoothed = f.position;
    f.covariance = {1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1e-6};
    f.quality = quality;
    fixes.push_back(f);
    chainage.push_back(c);
    t += dt;
  }
  // Fixes every `step` m from `from` to `to` inclusive (either direction), at whole steps.
  void run(double from, double to, double step) {
    const auto count = static_cast<long>(std::lround(std::abs(to - from) / step));
    const double s = to > from ? step : -step;
    for (long k = 0; k <= count; ++k) add(from + static_cast<double>(k) * s);
  }
};

}  // namespace gyrorts::testing

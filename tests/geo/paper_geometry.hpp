// paper_geometry.hpp: a synthetic layout like the paper's experiment and noise-free observations.
#pragma once

#include "geo/angles.hpp"
#include "geo/polar.hpp"
#include "geo/reductions.hpp"
#include "geo/types.hpp"

#include <array>
#include <cmath>

namespace gyrorts::geo::test {

// Grid point at a bearing and horizontal distance from another, with a height offset.
inline grid_point offset(const grid_point& from, double bearing_deg, double distance, double dh) {
  const double a = deg_to_rad(bearing_deg);
  return {from.northing + distance * std::cos(a), from.easting + distance * std::sin(a),
          from.height + dh};
}

// What the instrument at `station` (orientation omega, instrument height i) reads when sighting a
// reflector of height r on the mark `target`: the exact inverse of the reductions.
inline polar_observation observe(const grid_point& station, double omega, double instrument_height,
                                 const grid_point& target, double reflector_height,
                                 const reduction_params& params) {
  const double dn = target.northing - station.northing;
  const double de = target.easting - station.easting;
  const slope_zenith sz =
      slope_and_zenith_from_grid(std::hypot(dn, de), target.height - station.height,
                                 instrument_height, reflector_height, params);
  return {normalize_2pi(std::atan2(de, dn) - omega), sz.zenith, sz.slope};
}

// The paper's experiment as numbers: BS1 (control point A) in the roadway, the station on a
// support 17 m from it, and the four static targets 508-1..4 at 76.588, 93.783, 109.801 and
// 127.804 m from BS1 across the face (Table 2's distances).
struct paper_layout {
  grid_point bs1{3850123.456, 520654.321, -312.40};
  grid_point station = offset(bs1, 100.0, 17.0, 1.35);
  std::array<double, 4> distances{76.588, 93.783, 109.801, 127.804};
  std::array<grid_point, 4> targets{
      offset(bs1, 85.0, distances[0], 0.8), offset(bs1, 84.0, distances[1], 1.1),
      offset(bs1, 86.0, distances[2], 0.6), offset(bs1, 85.5, distances[3], 1.4)};
  double omega = deg_to_rad(37.123456);
  double instrument_height = 0.0;  // the instrument's trunnion axis is the station's "mark"
  double reflector_height = 0.0;
  reduction_params params{0.13, 6371000.0, -312.0, 1.000112};
};

}  // namespace gyrorts::geo::test

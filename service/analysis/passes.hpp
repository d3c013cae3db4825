// passes.hpp: a shearer track split into passes along the face, each with its best-fit line and
// its straightness (deviation from that line per metre of face).
#pragma once

#include "service/fix.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace gyrorts::service {

// A straight line in the horizontal plane: a point on it and its direction (azimuth, rad,
// clockwise from grid north).
struct line_2d {
  double northing = 0.0;
  double easting = 0.0;
  double azimuth = 0.0;
};

// Total least squares line through (northing, easting) points: through their centroid along the
// principal axis of their scatter (orthogonal distances minimised). The azimuth is in [0, pi).
// Throws std::invalid_argument for fewer than two points or points that are all the same.
line_2d fit_line_tls(std::span<const geo::grid_point> points);

// Signed perpendicular distance of p from the line, m: positive to the right of its direction
// (towards azimuth + 90 degrees).
double offset_from(const line_2d& line, const geo::grid_point& p);
// Distance along the line's direction from its point to p's foot, m.
double chainage_on(const line_2d& line, const geo::grid_point& p);

struct pass_options {
  // A reversal of the along-face direction counts only after the shearer went back at least this
  // far (m); a pass must span at least this much of the face. Excursions shorter than this
  // (stops, jitter, a short sump) stay inside the pass.
  double min_length = 10.0;
  // The face's direction. Default: the total least squares line of the whole track.
  std::optional<line_2d> face;
  // Deviations are averaged per this much of face (m): the straightness profile's resolution.
  double bin_length = 1.0;
  // Fixes with any of these quality bits are left out.
  std::uint32_t skip_quality = quality_kalman_rejected | quality_predicted;
};

// One metre (bin_length) of face: where along the face axis, and the track's mean offset there.
struct straightness_sample {
  double chainage = 0.0;  // m along the face axis (from its point), at the bin's mean position
  double offset = 0.0;    // m from the pass's best-fit line, positive to its right
  std::size_t n = 0;      // fixes averaged
};

struct shearer_pass {
  std::size_t index = 0;            // 0-based, oldest first
  std::size_t first = 0, last = 0;  // indices into the track given (inclusive)
  std::size_t n = 0;                // fixes used (quality-filtered) between first and last
  clock::time_point start, end;     // measurement epochs of the first and last fix
  double duration_s = 0.0;
  geo::grid_point start_position, end_position;
  geodetic_position start_geodetic, end_geodetic;  // the same two fixes' geodetic positions
  int direction = 0;                               // +1 along the face axis, -1 against it
  double length = 0.0;                             // m along the face axis from start to end
  double mean_speed = 0.0;                         // m/s, length / duration
  line_2d line;                // best-fit (TLS) line of the per-metre means, heading the
                               // direction of travel
  double max_deviation = 0.0;  // m, largest |offset| of the per-metre profile
  double rms_deviation = 0.0;  // m, RMS of the per-metre profile
  std::vector<straightness_sample> profile;
};

// Splits `track` (oldest first; throws std::invalid_argument otherwise) at the reversals of the
// along-face direction: end to end of the face, each pass at least min_length long.
std::vector<shearer_pass> split_passes(std::span<const fix> track,
                                       const pass_options& options = {});

// {"index","n","start","end","duration_s","direction","start_position":{northing,easting,height,
//  latitude,longitude,ellipsoidal_height},"end_position","length","mean_speed","line":{"northing","easting","azimuth_deg"},
//  "max_deviation","rms_deviation","profile":[{"chainage","offset","n"}]} (profile optional).
nlohmann::json to_json(const shearer_pass& p, bool with_profile = true);

}  // namespace gyrorts::service

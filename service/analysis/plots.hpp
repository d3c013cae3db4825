// plots.hpp: the report's SVG plots: errors per axis over time (the paper's Fig. 14), horizontal
// scatter with the error ellipse (Fig. 16), and a plan view of tracks and passes.
#pragma once

#include "geo/types.hpp"

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::service {

// One target's errors (measured minus truth, m) and their epochs (s since its first fix).
struct error_series {
  std::string label;
  std::vector<double> t;
  std::vector<geo::grid_point> error;
};

// Three stacked panels (east, north, height) in cm over time, one colour per series.
std::string error_time_series_svg(std::span<const error_series> series, std::string_view title);

// One equal-aspect panel per series: east/north errors in cm, the error ellipse of docs/method.md,
// Eq. 23/24 (about the truth, at the origin) and an arrow from the truth to the centroid of the
// fixes.
std::string error_scatter_svg(std::span<const error_series> series, std::string_view title);

struct plan_track {
  std::string label;
  std::vector<geo::grid_point> positions;  // in time order
};
struct plan_marker {
  std::string label;
  geo::grid_point position;
};
struct plan_segment {
  std::string label;
  geo::grid_point from, to;
};

// Easting right, northing up, equal scale: each track as a line (one colour each), the markers
// (control points, truths) as labelled triangles, the segments (passes' best-fit lines) dashed.
std::string plan_view_svg(std::span<const plan_track> tracks, std::span<const plan_marker> markers,
                          std::span<const plan_segment> segments, std::string_view title);

// "Nice" tick values (1, 2 or 5 times a power of ten) covering [lo, hi] with about `count` ticks.
std::vector<double> nice_ticks(double lo, double hi, int count);

}  // namespace gyrorts::service

// physics.hpp: from grid truth to what the instrument observes: the site's projection factors,
// the true sight (hz, zenith, slope) through the inverse reductions, tilt, noise and resolution.
#pragma once

#include "drivers/sim/scene.hpp"
#include "geo/crs.hpp"
#include "geo/reductions.hpp"
#include "geo/types.hpp"

#include <optional>

namespace gyrorts::sim {

// The projection at the site: convergence and scale factor at a grid position (exact, geo::crs),
// and the reduction parameters the service's forward reductions use there.
class site_geodesy {
 public:
  explicit site_geodesy(const site_params& site);

  const geo::crs& crs() const { return crs_; }
  // Convergence gamma (rad) and point scale factor at a grid position. The last position asked
  // for is cached (the station rarely moves).
  geo::projection_factors factors_at(const geo::grid_point& position) const;
  geo::reduction_params reduction_at(const geo::grid_point& station) const;

 private:
  site_params site_;
  geo::crs crs_;
  mutable std::optional<geo::grid_point> cached_at_;
  mutable geo::projection_factors cached_;
};

// The true sight from a station mark to a prism, as a perfect level instrument in face I would
// read it: hz = grid azimuth - omega (normalised), zenith and slope from the inverse reductions
// (so that geo's forward reductions turn them back into the truth exactly).
struct true_sight {
  double hz = 0.0;
  double v = 0.0;
  double slope = 0.0;
  double grid_azimuth = 0.0;
  double grid_distance = 0.0;
};

true_sight sight_between(const geo::grid_point& station_mark, double omega,
                         double instrument_height, const geo::grid_point& target_mark,
                         double reflector_height, const geo::reduction_params& params);

// The standing axis' tilt, resolved along the line of sight (length) and across it (cross) for a
// telescope at circle reading hz. tilt_x points at hz = 0, tilt_y at hz = pi/2.
struct incline {
  double cross = 0.0;
  double length = 0.0;
};
incline incline_at(double tilt_x, double tilt_y, double hz);

// The reading error an uncompensated tilt causes: v grows by the length incline, hz by the cross
// incline times cot(v) (the standing-axis error).
struct reading_error {
  double hz = 0.0;
  double v = 0.0;
};
reading_error tilt_error(const incline& tilt, double v);

// Rounds to a multiple of `resolution` (no rounding when it is 0).
double quantize(double value, double resolution);

// Face II readings of a face I sight: hz + pi, 2 pi - v.
void to_face_two(double& hz, double& v);

}  // namespace gyrorts::sim

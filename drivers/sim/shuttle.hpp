// shuttle.hpp: a mark shuttling along a polyline with a trapezoidal speed profile, reversing at
// each end after a dwell (the shearer between the two ends of the face). Pure and closed-form.
#pragma once

#include "drivers/sim/scene.hpp"
#include "geo/types.hpp"

#include <vector>

namespace gyrorts::sim {

class shuttle {
 public:
  explicit shuttle(const path_params& path);

  double length() const { return cumulative_.back(); }
  // Time to travel the path once, end to end (without the dwell), s.
  double leg_duration() const { return leg_time_; }
  // One full cycle: out, dwell, back, dwell, s.
  double period() const { return 2.0 * (leg_time_ + path_.dwell); }

  // Distance along the path at `t` seconds after boot, m.
  double station_at(double t) const;
  // Signed speed along the path (positive towards the last point), m/s.
  double speed_at(double t) const;
  // The mark at `t` seconds after boot.
  geo::grid_point position_at(double t) const;
  // The point `s` metres along the polyline (clamped to its ends).
  geo::grid_point point_along(double s) const;

 private:
  // Distance covered `tau` seconds into a leg, and its inverse.
  double leg_distance(double tau) const;
  double leg_time_for(double s) const;
  double leg_speed(double tau) const;
  // Where in the cycle (s) the mark is at t, with the cycle starting at the first point.
  double cycle_phase(double t) const;

  path_params path_;
  std::vector<double> cumulative_;
  double peak_speed_ = 0.0;
  double accel_time_ = 0.0;
  double leg_time_ = 0.0;
  double phase0_ = 0.0;
};

}  // namespace gyrorts::sim

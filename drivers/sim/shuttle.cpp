// shuttle.cpp: closed-form shuttle kinematics (trapezoidal speed, dwell, reversal).
#include "drivers/sim/shuttle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gyrorts::sim {

shuttle::shuttle(const path_params& path) : path_(path) {
  if (path_.points.size() < 2) throw std::invalid_argument("a path needs at least two points");
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < path_.points.size(); ++i) {
    const auto& a = path_.points[i - 1];
    const auto& b = path_.points[i];
    cumulative_.push_back(cumulative_.back() + std::hypot(b.northing - a.northing,
                                                          b.easting - a.easting,
                                                          b.height - a.height));
  }
  const double length = cumulative_.back();
  if (!(length > 0.0)) throw std::invalid_argument("a path needs a non-zero length");
  const double v = path_.speed;
  const double a = path_.accel;
  if (a <= 0.0) {
    peak_speed_ = v;
    accel_time_ = 0.0;
    leg_time_ = length / v;
  } else if (v * v / a >= length) {  // triangular: never reaches the cruise speed
    peak_speed_ = std::sqrt(a * length);
    accel_time_ = peak_speed_ / a;
    leg_time_ = 2.0 * accel_time_;
  } else {
    peak_speed_ = v;
    accel_time_ = v / a;
    leg_time_ = 2.0 * accel_time_ + (length - v * v / a) / v;
  }
  phase0_ = leg_time_for(std::clamp(path_.start, 0.0, length));
}

double shuttle::leg_distance(double tau) const {
  tau = std::clamp(tau, 0.0, leg_time_);
  const double a = path_.accel;
  const double ramp = 0.5 * a * accel_time_ * accel_time_;
  if (tau < accel_time_) return 0.5 * a * tau * tau;
  if (tau <= leg_time_ - accel_time_) return ramp + peak_speed_ * (tau - accel_time_);
  const double rest = leg_time_ - tau;
  return length() - 0.5 * a * rest * rest;
}

double shuttle::leg_speed(double tau) const {
  if (tau < 0.0 || tau > leg_time_) return 0.0;
  if (tau < accel_time_) return path_.accel * tau;
  if (tau <= leg_time_ - accel_time_) return peak_speed_;
  return path_.accel * (leg_time_ - tau);
}

double shuttle::leg_time_for(double s) const {
  const double a = path_.accel;
  const double ramp = 0.5 * a * accel_time_ * accel_time_;
  if (a > 0.0 && s < ramp) return std::sqrt(2.0 * s / a);
  if (s <= length() - ramp) return accel_time_ + (s - ramp) / peak_speed_;
  return leg_time_ - std::sqrt(2.0 * (length() - s) / a);
}

double shuttle::cycle_phase(double t) const {
  const double p = period();
  double phase = std::fmod(phase0_ + t, p);
  if (phase < 0.0) phase += p;
  return phase;
}

double shuttle::station_at(double t) const {
  const double phase = cycle_phase(t);
  const double dwell = path_.dwell;
  if (phase < leg_time_) return leg_distance(phase);
  if (phase < leg_time_ + dwell) return length();
  if (phase < 2.0 * leg_time_ + dwell) return length() - leg_distance(phase - leg_time_ - dwell);
  return 0.0;
}

double shuttle::speed_at(double t) const {
  const double phase = cycle_phase(t);
  const double dwell = path_.dwell;
  if (phase < leg_time_) return leg_speed(phase);
  if (phase < leg_time_ + dwell) return 0.0;
  if (phase < 2.0 * leg_time_ + dwell) return -leg_speed(phase - leg_time_ - dwell);
  return 0.0;
}

geo::grid_point shuttle::point_along(double s) const {
  s = std::clamp(s, 0.0, length());
  const auto upper = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  std::size_t i = static_cast<std::size_t>(upper - cumulative_.begin());
  if (i >= cumulative_.size()) i = cumulative_.size() - 1;
  if (i == 0) i = 1;
  const double span = cumulative_[i] - cumulative_[i - 1];
  const double f = span > 0.0 ? (s - cumulative_[i - 1]) / span : 0.0;
  const auto& a = path_.points[i - 1];
  const auto& b = path_.points[i];
  return {a.northing + f * (b.northing - a.northing), a.easting + f * (b.easting - a.easting),
          a.height + f * (b.height - a.height)};
}

geo::grid_point shuttle::position_at(double t) const {
  return point_along(station_at(t));
}

}  // namespace gyrorts::sim

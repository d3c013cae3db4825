// orientation.cpp: docs/method.md, Eq. 2, the set-up's omega, calibration of the gyro constant.
#include "geo/orientation.hpp"

#include "geo/angles.hpp"

#include <cmath>
#include <stdexcept>

namespace gyrorts::geo {

double grid_azimuth(double gyro_azimuth, double gyro_constant, double convergence) {
  return normalize_2pi(gyro_azimuth + gyro_constant - convergence);
}

double orientation_from_gyro(double hz_at_pointing, double gyro_azimuth, double gyro_constant,
                             double convergence) {
  return normalize_2pi(grid_azimuth(gyro_azimuth, gyro_constant, convergence) - hz_at_pointing);
}

double grid_bearing(const grid_point& from, const grid_point& to) {
  return normalize_2pi(std::atan2(to.easting - from.easting, to.northing - from.northing));
}

double gyro_constant_from_run(const baseline_run& run) {
  return normalize_pi(grid_bearing(run.from, run.to) + run.convergence - run.gyro_azimuth);
}

gyro_calibration calibrate_gyro_constant(std::span<const baseline_run> runs) {
  if (runs.empty()) throw std::invalid_argument("gyro calibration needs at least one run");
  // Average the differences from the first run so that values either side of +-pi stay together.
  const double reference = gyro_constant_from_run(runs.front());
  double sum = 0.0;
  for (const baseline_run& run : runs)
    sum += angle_difference(gyro_constant_from_run(run), reference);
  const double n = static_cast<double>(runs.size());
  const double mean_offset = sum / n;
  gyro_calibration out;
  out.runs = runs.size();
  out.gyro_constant = normalize_pi(reference + mean_offset);
  if (runs.size() > 1) {
    double squares = 0.0;
    for (const baseline_run& run : runs) {
      const double r = angle_difference(gyro_constant_from_run(run), reference) - mean_offset;
      squares += r * r;
    }
    out.sigma_single = std::sqrt(squares / (n - 1.0));
    out.sigma_mean = out.sigma_single / std::sqrt(n);
  }
  return out;
}

}  // namespace gyrorts::geo

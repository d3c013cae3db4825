// reductions.cpp: slope to horizontal, trigonometric levelling and the grid reduction, and inverse.
#include "geo/reductions.hpp"

#include <cmath>

namespace gyrorts::geo {

double horizontal_distance(double slope, double zenith) {
  return slope * std::sin(zenith);
}

double height_difference(double slope, double zenith, double instrument_height,
                         double reflector_height, const reduction_params& params) {
  const double d = horizontal_distance(slope, zenith);
  return slope * std::cos(zenith) +
         (1.0 - params.refraction_k) * d * d / (2.0 * params.earth_radius) + instrument_height -
         reflector_height;
}

double grid_reduction_factor(const reduction_params& params) {
  return params.earth_radius / (params.earth_radius + params.mean_height) * params.grid_scale;
}

double grid_distance(double horizontal, const reduction_params& params) {
  return horizontal * grid_reduction_factor(params);
}

slope_zenith slope_and_zenith_from_grid(double grid_dist, double height_difference_of_marks,
                                        double instrument_height, double reflector_height,
                                        const reduction_params& params) {
  // The horizontal distance follows from the grid distance alone, so the inverse is closed form:
  // s sin v = d and s cos v = dh - i + r - (1 - k) d^2 / (2R).
  const double d = grid_dist / grid_reduction_factor(params);
  const double vertical = height_difference_of_marks - instrument_height + reflector_height -
                          (1.0 - params.refraction_k) * d * d / (2.0 * params.earth_radius);
  return {std::hypot(d, vertical), std::atan2(d, vertical)};
}

}  // namespace gyrorts::geo

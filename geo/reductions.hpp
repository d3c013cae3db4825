// reductions.hpp: slope to horizontal, trigonometric levelling, height and grid-scale reduction.
#pragma once

namespace gyrorts::geo {

struct reduction_params {
  double refraction_k = 0.13;       // coefficient of refraction
  double earth_radius = 6371000.0;  // m
  double mean_height = 0.0;         // mean height of the lines above the ellipsoid, m
  double grid_scale = 1.0;          // point scale factor of the projection at the station
};

// d = s * sin(v), v the zenith angle.
double horizontal_distance(double slope, double zenith);

// Height of the reflector's mark above the instrument's mark:
// dh = s * cos(v) + (1 - k) * d^2 / (2R) + i - r.
double height_difference(double slope, double zenith, double instrument_height,
                         double reflector_height, const reduction_params& params);

// d_grid = d * R / (R + H) * k_grid.
double grid_distance(double horizontal, const reduction_params& params);
// The factor R / (R + H) * k_grid by which horizontal distances are multiplied.
double grid_reduction_factor(const reduction_params& params);

struct slope_zenith {
  double slope = 0.0;
  double zenith = 0.0;
};

// Inverse of the reductions: the slope distance and zenith angle the instrument would observe for
// a grid distance and a height difference between the marks (target mark minus station mark).
// Exactly inverts horizontal_distance, height_difference and grid_distance (iterated to 1e-12 m).
slope_zenith slope_and_zenith_from_grid(double grid_dist, double height_difference_of_marks,
                                        double instrument_height, double reflector_height,
                                        const reduction_params& params);

}  // namespace gyrorts::geo

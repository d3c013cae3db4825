// track_analysis.hpp: the paper's Tables 2-4 for a target's fixes against a truth (docs/method.md).
#pragma once

#include "geo/types.hpp"

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <cstddef>
#include <span>
#include <string>

namespace gyrorts::service {

struct track_analysis {
  std::string target;
  std::size_t n = 0;
  double rmse_east = 0.0, rmse_north = 0.0, rmse_height = 0.0, rmse_3d = 0.0;  // m (Eq. 21, 22)
  double distance_from_control_point = 0.0;  // m, 3D distance of the truth from the control point
  double relative_rmse = 0.0;                // rmse_3d / distance (Table 2)
  std::array<double, 3> covariance{};        // Eq. 23 about the truth: Qnn, Qee, Qne (m^2)
  double ellipse_major = 0.0, ellipse_minor = 0.0, ellipse_phi = 0.0;  // Eq. 24 (m, m, rad)
  double gyro_error_arcsec = 0.0;                                      // Table 4
};

// Fails with std::invalid_argument on an empty track.
track_analysis analyse_track(std::string target, std::span<const geo::grid_point> positions,
                             const geo::grid_point& truth, const geo::grid_point& control_point);

// The JSON keys of `gyrorts report` and GET /analysis.
nlohmann::json to_json(const track_analysis& a);

}  // namespace gyrorts::service

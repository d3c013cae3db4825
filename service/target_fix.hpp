// target_fix.hpp: one fix of a target's fused track (several stations' fixes in one filter), as
// streamed and stored.
#pragma once

#include "service/fix.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrorts::service {

struct target_fix {
  std::string target;
  std::int64_t seq = 0;  // per target, increasing within one run of the service
  clock::time_point t;   // the epoch of the station fix that made this update
  geo::grid_point position;
  geodetic_position geodetic;
  std::array<double, 9> covariance{};  // 3x3 row-major in (northing, easting, height), m^2
  std::array<double, 3> velocity{};    // m/s (northing, easting, height)
  std::vector<std::string> stations;   // the stations whose fixes it holds
  std::string updated_by;              // the station whose fix made this update
};

}  // namespace gyrorts::service

// fix.hpp: one measured target position, immutable once published (the unit of the stream and
// store).
#pragma once

#include "geo/polar.hpp"
#include "geo/types.hpp"

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

namespace gyrorts::service {

using clock = std::chrono::system_clock;

// Quality flags of a fix (bit set).
enum quality_flag : std::uint32_t {
  quality_ok = 0,
  quality_rc_warning = 1u << 0,       // the instrument answered with a warning rc that carried data
  quality_kalman_rejected = 1u << 1,  // the innovation gate rejected it; the filter did not use it
  quality_predicted = 1u << 2,        // position from prediction, no distance measured
  quality_stale_setup = 1u << 3,      // measured after a tilt jump, before the new set-up
};

// Where a fix is on the ellipsoid: latitude and longitude (deg) in the geographic CRS of the site's
// grid (CGCS2000 for the Chinese zones), and the ellipsoidal height (m): the grid height plus the
// site's geoid separation (docs/method.md, "Geodetic coordinates"). NaN when not known (a fix
// stored by a release that did not compute them, until it is completed from its grid coordinates).
struct geodetic_position {
  double latitude = std::numeric_limits<double>::quiet_NaN();
  double longitude = std::numeric_limits<double>::quiet_NaN();
  double ellipsoidal_height = std::numeric_limits<double>::quiet_NaN();
};

struct fix {
  std::string station;
  std::string target;
  std::int64_t setup_id = 0;
  std::int64_t seq = 0;  // per station, strictly increasing, never repeated (also across restarts)
  clock::time_point measured_at;
  clock::time_point received_at;
  geo::polar_observation observation;  // hz, v (rad), slope (m)
  geo::grid_point position;            // northing, easting, height
  geodetic_position geodetic;          // the same point as latitude, longitude, ellipsoidal height
  std::array<double, 9> covariance{};  // 3x3 row-major in (northing, easting, height), m^2
  // The sight's own part of it (the rest is the set-up's error, common to every fix of the set-up).
  std::array<double, 9> observation_covariance{};
  // The set-up it was computed from (mark, omega, their covariance); null when not known.
  std::shared_ptr<const geo::station_setup> setup;
  std::array<double, 3> velocity{};  // Kalman velocity (northing, easting, height), m/s
  geo::grid_point smoothed;          // Kalman position
  std::uint32_t quality = quality_ok;
};

}  // namespace gyrorts::service

// fusion_params.hpp: the settings of the fused tracks (the configuration's `fusion` block).
#pragma once

#include <cstddef>

namespace gyrorts::service::fusion {

struct consistency_params {
  double pair_window = 0.1;      // s: two stations' fixes this close in epoch are compared
  double threshold = 16.266236;  // chi-square, 3 degrees of freedom, 99.9 %
  std::size_t window = 10;       // the last comparisons of a pair that are kept
  std::size_t alert_after = 6;   // failures among them that raise the alert
  std::size_t clear_below = 2;   // failures among them under which an alert clears
};

struct fusion_params {
  double process_noise = 0.5;   // m/s^2: sigma of the target's acceleration
  double reorder_window = 0.3;  // s: a fix waits at most this long for other stations' earlier ones
  double station_timeout = 2.0;  // s without a fix: the station no longer contributes
  double max_gap = 10.0;         // s without any fix: the track starts again on the next
  // Each station's set-up error a state of the filter (true), or each fix's full covariance its
  // own noise (false: the set-up's error taken as independent from fix to fix).
  bool estimate_setup_errors = true;
  consistency_params consistency;
};

}  // namespace gyrorts::service::fusion

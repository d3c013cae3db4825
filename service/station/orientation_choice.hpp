// orientation_choice.hpp: does a set-up orient by the gyro or by the control points alone, and why.
#pragma once

#include "service/config/config.hpp"

#include <optional>
#include <string>

namespace gyrorts::service {

// What the choice depends on: the instrument, the station's control points, the resetup block of
// its configuration, and the station's history since the service started.
struct orientation_inputs {
  bool gyro = false;                    // the instrument has a gyro (in use)
  std::size_t control_points = 0;       // control points the station lists
  resetup_config policy;                // stations[].resetup
  bool north_seek_since_start = false;  // a north seek of this station finished since the start
  // The control points were tried without the gyro in this set-up and fewer than two registered.
  bool control_points_failed = false;
  int setups_without_gyro = 0;  // set-ups oriented without the gyro since the last north seek
  std::optional<double> hours_since_north_seek;  // since the last north seek finished; none: none
};

enum class orientation_by { gyro, control_points };

struct orientation_choice {
  orientation_by by = orientation_by::gyro;
  std::string reason;  // for the station's event: why the gyro runs or does not
};

// The rule (docs/configuration.md, "stations[].resetup"), first match wins:
//  1. no gyro: the control points (a free station; two or more are needed);
//  2. fewer than two control points: the gyro (one control point gives no orientation);
//  3. resetup.north_seek "always": the gyro;
//  4. no north seek since the start: the gyro (the first set-up checks the control points);
//  5. the control points did not suffice in this set-up: the gyro;
//  6. the scheduled check by set-ups: every gyro_check_every_setups-th set-up runs the gyro;
//  7. the scheduled check by time: gyro_check_every_hours since the last north seek;
//  8. otherwise the control points: a free station without a north seek.
orientation_choice choose_orientation(const orientation_inputs& in);

}  // namespace gyrorts::service

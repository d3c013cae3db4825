// automatic_mode.hpp: the automatic mode's choice in a waiting state, as a pure function.
#pragma once

#include "service/station/state_machine.hpp"

#include <chrono>
#include <optional>

namespace gyrorts::service {

// What the choice depends on: the state, the station's failure counters and its set-up so far.
struct automatic_inputs {
  station_state state = station_state::idle;
  int setup_failures = 0;          // set-ups that failed in a row (levelling, north seek)
  int control_point_failures = 0;  // control point searches or registrations that failed in a row
  int max_control_point_failures = 5;
  bool free_station = false;               // setup_method "free_station"
  bool every_control_point_tried = false;  // each configured control point searched once
  bool has_sights = false;                 // at least one control point registered
  bool found_is_valid = false;             // the prism found passed its checks
  bool has_target = false;                 // a target configured, or one requested
  int target_failures = 0;                 // target searches that failed in a row
  // The set-up orients without the gyro although the station has one: after as many control
  // point failures in a row as `control_points`, it falls back to a north seek (orient).
  bool gyro_fallback = false;
  int control_points = 0;  // control points the station lists
};

// The instruction an operator would give and how long to wait before it.
struct automatic_step {
  station_event_kind instruction = station_event_kind::level;
  std::chrono::milliseconds delay{0};
  bool operator==(const automatic_step&) const = default;
};

// None in a state that waits for the instrument (a job runs) or for an operator (set_up without
// a target). gave_up is not an instruction: the station answers it itself (to `alert`).
std::optional<automatic_step> automatic_choice(const automatic_inputs& in);

}  // namespace gyrorts::service

// station_event.hpp: one stored and streamed event of a station (state change, command, fault,
// alert).
#pragma once

#include <chrono>
#include <string>

namespace gyrorts::service {

struct station_event {
  // alert: a check across stations (the fused track's consistency) raised or cleared; `state` is
  // the station's state when it came.
  enum class kind { state_change, command, fault, alert };
  kind type = kind::state_change;
  std::string station;
  std::chrono::system_clock::time_point t;
  std::string from_state;  // state_change: previous state
  std::string state;       // state after the event
  std::string reason;      // why: the instruction, the instrument response, or the fault
  std::string role;        // command: the role that gave it (operator, auto, ...)
};

}  // namespace gyrorts::service

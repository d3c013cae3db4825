// state_machine.hpp: the station's states, events and the one transition table (the paper's Fig.
// 4).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace gyrorts::service {

enum class station_state : std::uint8_t {
  disconnected,               // no link to the instrument
  idle,                       // connected, nothing set up
  levelling,                  // levelling device running
  orienting,                  // gyro north seek running
  ready_for_control_point,    // levelled and oriented: waiting for "search"
  searching_control_point,    // ATR / PowerSearch in the control point's window
  control_point_found,        // a prism was found: accept or refuse
  registering_control_point,  // measuring the accepted control point, computing the set-up
  set_up,                     // station known: ready for a target
  searching_target,           // ATR / PowerSearch for the target
  target_found,               // a prism was found: accept (it is the target) or refuse
  tracking,                   // the tracking-measuring loop
  target_lost,                // automatic re-acquisition failed: retrying with backoff
  alert,                      // repeated failures: needs attention, no tight loop
  calibrating_gyro,           // north seeks on the set-up from control points: the gyro constant
};

enum class station_event_kind : std::uint8_t {
  // Instructions (API or automatic mode).
  level,
  orient,
  search_control_point,
  accept,
  refuse,
  register_setup,
  search_target,
  track,
  stop,
  moved,
  reset,
  calibrate_gyro,  // a gyro calibration (the API route gyro_calibrations, with a number of runs)
  // Responses of the instrument (or of the station's own computation).
  connected,
  link_lost,
  levelled,
  level_failed,
  oriented,
  orient_failed,
  found,
  not_found,
  registered,        // set-up computed: enough control points
  sight_registered,  // one control point stored, more to observe (free station)
  register_failed,
  lost,
  gave_up,             // re-acquisition or repeated control point failures exhausted: alert
  calibrated,          // the calibration's runs are done and it is stored
  calibration_failed,  // a north seek failed, or the calibration could not be stored
};

// The numbers of states and events (state_machine.cpp checks them against the last enumerator).
inline constexpr std::size_t station_state_count = 15;
inline constexpr std::size_t station_event_count = 27;

std::string_view to_string(station_state state);
std::string_view to_string(station_event_kind event);
std::optional<station_state> parse_state(std::string_view name);
// Instructions by their API name ("level", "search_control_point", "register", ...).
std::optional<station_event_kind> parse_instruction(std::string_view name);
bool is_instruction(station_event_kind event);

struct transition_row {
  station_state from;
  station_event_kind event;
  station_state to;
};

// The whole table; an (state, event) pair that is not in it is not valid in that state.
std::span<const transition_row> transition_table();

// The next state, or nothing when the event is not valid in `from`.
std::optional<station_state> next_state(station_state from, station_event_kind event);

}  // namespace gyrorts::service

// state_machine.cpp: the transition table and the names of states and events.
#include "service/station/state_machine.hpp"

#include <algorithm>
#include <array>

namespace gyrorts::service {
namespace {

using s = station_state;
using e = station_event_kind;

constexpr std::array<std::string_view, station_state_count> state_names{
    "disconnected",
    "idle",
    "levelling",
    "orienting",
    "ready_for_control_point",
    "searching_control_point",
    "control_point_found",
    "registering_control_point",
    "set_up",
    "searching_target",
    "target_found",
    "tracking",
    "target_lost",
    "alert",
    "calibrating_gyro",
};

constexpr std::array<std::string_view, station_event_count> event_names{
    "level",
    "orient",
    "search_control_point",
    "accept",
    "refuse",
    "register",
    "search_target",
    "track",
    "stop",
    "moved",
    "reset",
    "calibrate_gyro",
    "connected",
    "link_lost",
    "levelled",
    "level_failed",
    "oriented",
    "orient_failed",
    "found",
    "not_found",
    "registered",
    "sight_registered",
    "register_failed",
    "lost",
    "gave_up",
    "calibrated",
    "calibration_failed",
};

// The counts end at the last enumerator, and every one has a name (an array initialised with fewer
// names than its size would pad with empty ones).
static_assert(static_cast<std::size_t>(s::calibrating_gyro) + 1 == station_state_count,
              "station_state_count must follow the last station_state");
static_assert(static_cast<std::size_t>(e::calibration_failed) + 1 == station_event_count,
              "station_event_count must follow the last station_event_kind");
constexpr bool all_named(const auto& names) {
  return std::none_of(names.begin(), names.end(), [](std::string_view n) { return n.empty(); });
}
static_assert(all_named(state_names), "a station_state without a name");
static_assert(all_named(event_names), "a station_event_kind without a name");

// Rows common to several states are spelled out: the table is the one place to read.
constexpr std::array table{
    // Link.
    transition_row{s::disconnected, e::connected, s::idle},
    // Set-up stage.
    transition_row{s::idle, e::level, s::levelling},
    transition_row{s::levelling, e::levelled, s::orienting},
    transition_row{s::levelling, e::level_failed, s::idle},
    // No levelling device and a tilt beyond the compensator: a person levels it, then "level".
    transition_row{s::levelling, e::gave_up, s::alert},
    transition_row{s::alert, e::level, s::levelling},
    transition_row{s::idle, e::orient, s::orienting},
    transition_row{s::orienting, e::oriented, s::ready_for_control_point},
    transition_row{s::orienting, e::orient_failed, s::idle},
    // No gyro, and not enough control points to orient from.
    transition_row{s::orienting, e::gave_up, s::alert},
    transition_row{s::ready_for_control_point, e::search_control_point, s::searching_control_point},
    transition_row{s::ready_for_control_point, e::orient, s::orienting},
    transition_row{s::ready_for_control_point, e::register_setup, s::registering_control_point},
    transition_row{s::searching_control_point, e::not_found, s::ready_for_control_point},
    transition_row{s::searching_control_point, e::found, s::control_point_found},
    transition_row{s::searching_control_point, e::stop, s::ready_for_control_point},
    transition_row{s::control_point_found, e::refuse, s::ready_for_control_point},
    transition_row{s::control_point_found, e::accept, s::registering_control_point},
    transition_row{s::registering_control_point, e::registered, s::set_up},
    transition_row{s::registering_control_point, e::sight_registered, s::ready_for_control_point},
    transition_row{s::registering_control_point, e::register_failed, s::ready_for_control_point},
    transition_row{s::ready_for_control_point, e::gave_up, s::alert},
    // Measuring stage.
    transition_row{s::set_up, e::search_target, s::searching_target},
    transition_row{s::set_up, e::search_control_point, s::searching_control_point},
    transition_row{s::searching_target, e::not_found, s::set_up},
    transition_row{s::searching_target, e::found, s::target_found},
    transition_row{s::searching_target, e::stop, s::set_up},
    transition_row{s::target_found, e::refuse, s::set_up},
    transition_row{s::target_found, e::accept, s::tracking},
    transition_row{s::target_found, e::track, s::tracking},
    transition_row{s::tracking, e::lost, s::searching_target},
    transition_row{s::tracking, e::stop, s::set_up},
    transition_row{s::searching_target, e::gave_up, s::target_lost},
    transition_row{s::target_lost, e::search_target, s::searching_target},
    transition_row{s::target_lost, e::stop, s::set_up},
    // Support advance: set up again from levelling.
    transition_row{s::idle, e::moved, s::levelling},
    transition_row{s::ready_for_control_point, e::moved, s::levelling},
    transition_row{s::control_point_found, e::moved, s::levelling},
    transition_row{s::set_up, e::moved, s::levelling},
    transition_row{s::target_found, e::moved, s::levelling},
    // A support controller says so at the advance, when the prism's lock has just gone.
    transition_row{s::searching_target, e::moved, s::levelling},
    transition_row{s::tracking, e::moved, s::levelling},
    transition_row{s::target_lost, e::moved, s::levelling},
    transition_row{s::alert, e::moved, s::levelling},
    // Start again from scratch (keeps the link).
    transition_row{s::levelling, e::reset, s::idle},
    transition_row{s::orienting, e::reset, s::idle},
    transition_row{s::ready_for_control_point, e::reset, s::idle},
    transition_row{s::searching_control_point, e::reset, s::idle},
    transition_row{s::control_point_found, e::reset, s::idle},
    transition_row{s::registering_control_point, e::reset, s::idle},
    transition_row{s::set_up, e::reset, s::idle},
    transition_row{s::searching_target, e::reset, s::idle},
    transition_row{s::target_found, e::reset, s::idle},
    transition_row{s::tracking, e::reset, s::idle},
    transition_row{s::target_lost, e::reset, s::idle},
    transition_row{s::alert, e::reset, s::idle},
    // The link can drop in every connected state.
    transition_row{s::idle, e::link_lost, s::disconnected},
    transition_row{s::levelling, e::link_lost, s::disconnected},
    transition_row{s::orienting, e::link_lost, s::disconnected},
    transition_row{s::ready_for_control_point, e::link_lost, s::disconnected},
    transition_row{s::searching_control_point, e::link_lost, s::disconnected},
    transition_row{s::control_point_found, e::link_lost, s::disconnected},
    transition_row{s::registering_control_point, e::link_lost, s::disconnected},
    transition_row{s::set_up, e::link_lost, s::disconnected},
    transition_row{s::searching_target, e::link_lost, s::disconnected},
    transition_row{s::target_found, e::link_lost, s::disconnected},
    transition_row{s::tracking, e::link_lost, s::disconnected},
    transition_row{s::target_lost, e::link_lost, s::disconnected},
    transition_row{s::alert, e::link_lost, s::disconnected},
    // Gyro calibration on a set-up from control points (docs/method.md): from set_up, tracking or
    // target_lost; back to set_up when done, failed or stopped (the station then searches the
    // target it tracked before). An interrupted calibration stores nothing.
    transition_row{s::set_up, e::calibrate_gyro, s::calibrating_gyro},
    transition_row{s::tracking, e::calibrate_gyro, s::calibrating_gyro},
    transition_row{s::target_lost, e::calibrate_gyro, s::calibrating_gyro},
    transition_row{s::calibrating_gyro, e::calibrated, s::set_up},
    transition_row{s::calibrating_gyro, e::calibration_failed, s::set_up},
    transition_row{s::calibrating_gyro, e::stop, s::set_up},
    transition_row{s::calibrating_gyro, e::moved, s::levelling},
    transition_row{s::calibrating_gyro, e::reset, s::idle},
    transition_row{s::calibrating_gyro, e::link_lost, s::disconnected},
};

}  // namespace

std::string_view to_string(station_state state) {
  return state_names.at(static_cast<std::size_t>(state));
}

std::string_view to_string(station_event_kind event) {
  return event_names.at(static_cast<std::size_t>(event));
}

std::optional<station_state> parse_state(std::string_view name) {
  for (std::size_t i = 0; i < state_names.size(); ++i) {
    if (state_names[i] == name) return static_cast<station_state>(i);
  }
  return std::nullopt;
}

bool is_instruction(station_event_kind event) {
  return static_cast<std::size_t>(event) <= static_cast<std::size_t>(e::calibrate_gyro);
}

std::optional<station_event_kind> parse_instruction(std::string_view name) {
  for (std::size_t i = 0; i < event_names.size(); ++i) {
    const auto event = static_cast<station_event_kind>(i);
    if (event_names[i] == name && is_instruction(event)) return event;
  }
  return std::nullopt;
}

std::span<const transition_row> transition_table() {
  return table;
}

std::optional<station_state> next_state(station_state from, station_event_kind event) {
  for (const auto& row : table) {
    if (row.from == from && row.event == event) return row.to;
  }
  return std::nullopt;
}

}  // namespace gyrorts::service

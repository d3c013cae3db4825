// station_table_test.cpp: every row of the transition table, taken by the real station over the
// scripted instrument: brought into the row's state, given the row's event (an instruction, an
// answer of the instrument, a fault), it must go to the row's next state.
#include "geo/angles.hpp"
#include "service/station/state_machine.hpp"
#include "tests/service/station_rig.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>

namespace gyrorts::test {
namespace {

using service::station_event_kind;
using service::station_state;
using st = service::station_state;
using ev = service::station_event_kind;
using namespace std::chrono_literals;

constexpr auto long_time = std::chrono::minutes(10);

std::string name(st s) {
  return std::string(service::to_string(s));
}

bool called(const station_rig& r, const std::string& operation) {
  return std::find(r.script->calls.begin(), r.script->calls.end(), operation) !=
         r.script->calls.end();
}

// The operation that keeps a job state busy while `takes` holds it.
const char* held_operation(st s) {
  switch (s) {
    case st::levelling:
      return "level";
    case st::orienting:
      return "north_seek";
    case st::searching_control_point:
    case st::searching_target:
      return "search";
    case st::registering_control_point:
      return "measure";
    default:
      return nullptr;
  }
}

// The first operation a job state's job asks of the instrument (a link fault there ends the job).
const char* first_operation(st s) {
  switch (s) {
    case st::levelling:
      return "level";
    case st::orienting:
      return "north_seek";
    case st::searching_control_point:
    case st::searching_target:
      return "set_prism_constant";
    case st::registering_control_point:
    case st::tracking:
      return "measure";
    default:
      return nullptr;
  }
}

// Brings a started rig into `s`, instructing as an operator does. With `hold`, the job of a job
// state is kept busy so the state lasts; `before_last` runs just before the last instruction.
bool bring(station_rig& r, st s, bool hold, const std::function<void()>& before_last = {}) {
  // The instruction that enters `target`: with `hold` the state lasts and is waited for; without,
  // a job state may already be left again, so its entry is waited for.
  const auto last = [&](const char* instruction, st target) {
    if (hold && held_operation(target)) r.script->takes[held_operation(target)] = long_time;
    if (before_last) before_last();
    const auto before = r.entries(name(target));
    if (!r.command(instruction).has_value()) return false;
    if (hold || !first_operation(target)) return r.reach(target);
    return r.run_until([&] { return r.entries(name(target)) > before; });
  };
  switch (s) {
    case st::disconnected:
      return r.state() == st::disconnected;
    case st::idle:
      return r.reach(st::idle);
    case st::levelling:
      return r.reach(st::idle) && last("level", st::levelling);
    case st::orienting:
      if (hold) r.script->takes["north_seek"] = long_time;
      return r.reach(st::idle) && last("level", st::orienting);
    case st::ready_for_control_point:
      return r.reach(st::idle) && last("level", st::ready_for_control_point);
    case st::searching_control_point:
      return bring(r, st::ready_for_control_point, false) &&
             last("search_control_point", st::searching_control_point);
    case st::control_point_found:
      return bring(r, st::ready_for_control_point, false) &&
             last("search_control_point", st::control_point_found);
    case st::registering_control_point:
      return bring(r, st::control_point_found, false) &&
             last("accept", st::registering_control_point);
    case st::set_up:
      return bring(r, st::control_point_found, false) && last("accept", st::set_up);
    case st::searching_target:
      return bring(r, st::set_up, false) && last("search_target", st::searching_target);
    case st::target_found:
      return bring(r, st::set_up, false) && last("search_target", st::target_found);
    case st::tracking:
      return bring(r, st::target_found, false) && last("track", st::tracking);
    case st::target_lost:
      if (!bring(r, st::tracking, false)) return false;
      r.script->prism("face-1")->hidden = true;
      return r.reach(st::target_lost);
    case st::alert:
      return false;  // reached by its own recipe (the automatic mode gives up)
    case st::calibrating_gyro:
      return false;  // reached by its own recipe (take_calibration_row)
  }
  return false;
}

// The automatic mode gives up after one control point failure: the state alert; then manual.
bool bring_to_alert(station_rig& r) {
  if (!r.reach(st::alert)) return false;
  return r.command("manual").has_value();
}

// A free station on CP1 and CP2 (what a gyro calibration needs), in manual mode: set_up.
bool bring_free_station(station_rig& r) {
  return bring(r, st::control_point_found, false) && r.command("accept").has_value() &&
         r.run_until([&] {
           return r.saw_transition("registering_control_point", "ready_for_control_point");
         }) &&
         r.command("search_control_point").has_value() && r.reach(st::control_point_found) &&
         r.command("accept").has_value() && r.reach(st::set_up);
}

// The rows into and out of calibrating_gyro.
std::string take_calibration_row(const service::transition_row& row) {
  station_rig r;
  r.config.setup_method = "free_station";
  r.config.control_points = {"CP1", "CP2"};
  const std::string event_name(service::to_string(row.event));
  const auto taken = [&] {
    return r.run_until([&] { return r.saw_transition(name(row.from), event_name, name(row.to)); });
  };
  const auto event = row.event;
  r.start();
  if (!bring_free_station(r)) return "could not set up by free station";
  if (row.from == st::tracking || row.from == st::target_lost) {
    if (!r.command("search_target", "face-1").has_value() || !r.reach(st::target_found) ||
        !r.command("track").has_value() || !r.reach(st::tracking))
      return "could not reach tracking";
    if (row.from == st::target_lost) {
      r.script->prism("face-1")->hidden = true;
      if (!r.reach(st::target_lost)) return "could not reach target_lost";
    }
  }
  if (event == ev::calibrate_gyro) {
    const auto answer = r.calibrate(2);
    if (!answer) return "the calibration was refused: " + answer.error().message;
    return taken() ? std::string() : "never " + name(row.from) + " -> " + name(row.to);
  }
  // From calibrating_gyro: the runs last while an instruction or a fault ends them; they end by
  // themselves for `calibrated`, and the store fails for `calibration_failed`.
  if (event == ev::calibration_failed) r.store_fails = true;
  if (event == ev::link_lost) {
    r.script->fail_next["north_seek"] = {fake_errc::link_down};
  } else if (event != ev::calibrated && event != ev::calibration_failed) {
    r.script->takes["north_seek"] = long_time;
  }
  if (!r.calibrate(2).has_value()) return "could not start a calibration";
  if (service::is_instruction(event)) {
    if (!r.reach(st::calibrating_gyro)) return "not calibrating";
    const auto answer = r.command(event_name);
    if (!answer) return "the instruction was refused: " + answer.error().message;
  }
  if (!taken()) return "never " + name(row.from) + " -> " + name(row.to);
  // Only a calibration that ended with `calibrated` is stored.
  if ((event == ev::calibrated) != (r.calibrations.size() == 1))
    return std::to_string(r.calibrations.size()) + " calibrations stored";
  return {};
}

// Runs one row on a fresh rig; an empty string when the station took the row, else what happened.
std::string take_row(const service::transition_row& row) {
  if (row.from == st::calibrating_gyro || row.event == ev::calibrate_gyro)
    return take_calibration_row(row);
  station_rig r;
  const std::string event_name(service::to_string(row.event));
  const auto taken = [&] {
    return r.run_until([&] { return r.saw_transition(name(row.from), event_name, name(row.to)); });
  };
  const bool job_state = first_operation(row.from) != nullptr || held_operation(row.from);
  const auto event = row.event;
  std::function<void()> before_last;

  // Arrangements that must precede the state (the job runs as the state is entered).
  if (row.from == st::disconnected) r.script->refuse_connect = true;
  if (row.from == st::alert) {
    r.config.automatic = true;
    r.config.max_control_point_failures = 1;
    r.script->prism("CP1")->hidden = true;
  }
  if (row.from == st::ready_for_control_point && event == ev::gave_up) {
    // The automatic mode gives up in ready_for_control_point after the failures allowed.
    r.config.automatic = true;
    r.config.max_control_point_failures = 1;
    r.script->prism("CP1")->hidden = true;
  }
  const bool two_sights = (row.from == st::registering_control_point &&
                           (event == ev::sight_registered || event == ev::register_failed)) ||
                          (row.from == st::ready_for_control_point && event == ev::register_setup);
  if (two_sights) {
    r.config.setup_method = "free_station";
    r.config.control_points = {"CP1", "CP2"};
  }
  if (row.from == st::registering_control_point && event == ev::register_failed) {
    // The second control point on the first one's mark: the sights are degenerate.
    auto& cps = r.items->control_points;
    cps[1].northing = cps[0].northing;
    cps[1].easting = cps[0].easting;
    cps[1].height = cps[0].height;
    r.script->prisms.erase(r.script->prisms.begin() + 1);
  }
  if (job_state && event == ev::link_lost) {
    before_last = [&] {
      r.script->fail_next[first_operation(row.from)] = {fake_errc::link_down};
    };
  }
  if (row.from == st::levelling && event == ev::gave_up) {
    // No levelling device, and the compensator reads a tilt beyond its range.
    r.script->has.levelling_device = false;
    r.script->cross_tilt = geo::arcsec_to_rad(300.0);
  }
  // No gyro, and a single control point to orient from.
  if (row.from == st::orienting && event == ev::gave_up) r.script->has.gyro = false;
  if (event == ev::level_failed) r.script->level_ok = false;
  if (event == ev::orient_failed) r.script->fail_next["north_seek"] = {fake_errc::failed};
  if (event == ev::not_found && row.from == st::searching_control_point)
    r.script->prism("CP1")->hidden = true;
  if (event == ev::not_found && row.from == st::searching_target)
    before_last = [&] {
      r.script->prism("face-1")->hidden = true;
    };
  if (event == ev::gave_up && row.from == st::searching_target) {
    // A loss while tracking, then nothing found by the three searches: gave_up.
    r.start();
    if (!bring(r, st::tracking, false)) return "could not reach tracking";
    r.script->prism("face-1")->hidden = true;
    if (!taken()) return "no gave_up after the loss";
    return {};
  }
  r.start();

  // Into the row's state. The registering rows with two sights register CP1 first.
  bool there = false;
  const bool hold = !(job_state && (event == ev::link_lost)) && event != ev::levelled &&
                    event != ev::level_failed && event != ev::oriented &&
                    event != ev::orient_failed && event != ev::found && event != ev::not_found &&
                    event != ev::registered && event != ev::sight_registered &&
                    event != ev::register_failed && event != ev::lost;
  if (row.from == st::alert) {
    there = bring_to_alert(r);
  } else if (row.from == st::ready_for_control_point && event == ev::gave_up) {
    there = taken();
    return there ? std::string() : "the automatic mode did not give up";
  } else if (row.from == st::ready_for_control_point && event == ev::register_setup) {
    there = bring(r, st::control_point_found, false) && r.command("accept").has_value() &&
            r.run_until([&] {
              return r.saw_transition("registering_control_point", "ready_for_control_point");
            });
  } else if (two_sights) {
    // CP1 registered; then CP2 searched and accepted (into registering_control_point).
    there = bring(r, st::control_point_found, false) && r.command("accept").has_value() &&
            r.run_until([&] {
              return r.saw_transition("registering_control_point", "ready_for_control_point");
            }) &&
            r.command("search_control_point").has_value() && r.reach(st::control_point_found);
    if (there) {
      r.command("accept");
      return taken() ? std::string() : "registering did not end in " + name(row.to);
    }
  } else if (event == ev::connected) {
    there = r.run_until([&] { return called(r, "connect"); });
  } else if (event == ev::levelled || event == ev::level_failed || event == ev::oriented ||
             event == ev::orient_failed || event == ev::found || event == ev::not_found ||
             event == ev::registered || event == ev::lost ||
             (job_state && event == ev::link_lost) ||
             (event == ev::gave_up && (row.from == st::levelling || row.from == st::orienting))) {
    // Answers of the instrument: the job of the row's state gives them as it runs.
    if (event == ev::lost) {
      if (!bring(r, st::tracking, false)) return "could not reach tracking";
      r.script->prism("face-1")->hidden = true;
    } else {
      // Reach the state before `from`, then the instruction that enters it (and runs its job).
      bring(r, row.from, false, before_last);
    }
    return taken() ? std::string() : "never " + name(row.from) + " -> " + name(row.to);
  } else {
    there = bring(r, row.from, hold, before_last);
  }
  if (!there || r.state() != row.from) return "could not bring the station into " + name(row.from);
  r.events.clear();

  // The event itself.
  if (event == ev::connected) {
    r.script->refuse_connect = false;
  } else if (event == ev::link_lost) {
    r.script->connected = false;  // a cut cable: the link check notices
  } else if (service::is_instruction(event)) {
    const auto answer = r.command(std::string(service::to_string(event)));
    if (!answer) return "the instruction was refused: " + answer.error().message;
  } else {
    return "no recipe for the event " + std::string(service::to_string(event));
  }
  if (!taken()) return "never " + name(row.from) + " -> " + name(row.to);
  return {};
}

TEST(StationTable, EveryRowIsTakenByTheStation) {
  int rows = 0;
  for (const auto& row : service::transition_table()) {
    ++rows;
    SCOPED_TRACE(name(row.from) + " --" + std::string(service::to_string(row.event)) + "--> " +
                 name(row.to));
    EXPECT_EQ(take_row(row), "");
  }
  EXPECT_EQ(rows, static_cast<int>(service::transition_table().size()));
  EXPECT_GT(rows, 60);
}

}  // namespace
}  // namespace gyrorts::test

// automatic_mode_test.cpp: the automatic mode's choice per waiting state, as docs/configuration.md
// ("Automatic mode") states it, without a station or an instrument.
#include "service/station/automatic_mode.hpp"

#include <gtest/gtest.h>

#include <string>

namespace gyrorts::service {
namespace {

using e = station_event_kind;
using s = station_state;
using std::chrono::milliseconds;

struct row {
  std::string what;
  automatic_inputs in;
  std::optional<automatic_step> expected;
};

automatic_inputs at(s state) {
  automatic_inputs in;
  in.state = state;
  return in;
}
template <class F>
automatic_inputs at(s state, F&& set) {
  auto in = at(state);
  set(in);
  return in;
}
automatic_step step(e instruction, int delay_ms = 0) {
  return {instruction, milliseconds(delay_ms)};
}

TEST(AutomaticMode, EachWaitingStateGivesTheDocumentedInstructionAfterTheDocumentedDelay) {
  const std::vector<row> table{
      // idle: level, 1 s later per set-up failure in a row, at most 30 s.
      {"idle", at(s::idle), step(e::level)},
      {"idle after 3 set-up failures", at(s::idle, [](auto& i) { i.setup_failures = 3; }),
       step(e::level, 3000)},
      {"idle after 45 set-up failures", at(s::idle, [](auto& i) { i.setup_failures = 45; }),
       step(e::level, 30000)},
      // ready_for_control_point: search, 0.5 s later per failure (at most 4 s); give up at the
      // limit; a free station with every point tried and a sight registers.
      {"ready", at(s::ready_for_control_point), step(e::search_control_point)},
      {"ready after 2 failures",
       at(s::ready_for_control_point, [](auto& i) { i.control_point_failures = 2; }),
       step(e::search_control_point, 1000)},
      {"ready after 4 of 10 failures",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.control_point_failures = 4;
            i.max_control_point_failures = 10;
          }),
       step(e::search_control_point, 2000)},
      {"ready after 9 of 10 failures",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.control_point_failures = 9;
            i.max_control_point_failures = 10;
          }),
       step(e::search_control_point, 4000)},
      {"ready at the failure limit",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.control_point_failures = 5;
            i.max_control_point_failures = 5;
          }),
       step(e::gave_up)},
      {"free station, every point tried, a sight",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.free_station = true;
            i.every_control_point_tried = true;
            i.has_sights = true;
          }),
       step(e::register_setup)},
      {"free station, every point tried, no sight",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.free_station = true;
            i.every_control_point_tried = true;
          }),
       step(e::search_control_point)},
      {"backsight, every point tried, a sight",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.every_control_point_tried = true;
            i.has_sights = true;
          }),
       step(e::search_control_point)},
      // Without the gyro on a station that has one: after as many failures in a row as control
      // points (at most the failure limit), orient, i.e. run the north seek, before any alert.
      {"without the gyro, 1 failure of 2 control points",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.gyro_fallback = true;
            i.control_points = 2;
            i.control_point_failures = 1;
          }),
       step(e::search_control_point, 500)},
      {"without the gyro, 2 failures of 2 control points",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.gyro_fallback = true;
            i.control_points = 2;
            i.control_point_failures = 2;
          }),
       step(e::orient)},
      {"without the gyro, 3 control points and a failure limit of 3",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.gyro_fallback = true;
            i.control_points = 8;
            i.max_control_point_failures = 3;
            i.control_point_failures = 3;
          }),
       step(e::orient)},
      {"with the gyro, 2 failures of 2 control points",
       at(s::ready_for_control_point,
          [](auto& i) {
            i.control_points = 2;
            i.control_point_failures = 2;
          }),
       step(e::search_control_point, 1000)},
      // found: accept a valid prism, refuse another.
      {"control point found, valid",
       at(s::control_point_found, [](auto& i) { i.found_is_valid = true; }), step(e::accept)},
      {"control point found, invalid", at(s::control_point_found), step(e::refuse)},
      {"target found, valid", at(s::target_found, [](auto& i) { i.found_is_valid = true; }),
       step(e::accept)},
      {"target found, invalid", at(s::target_found), step(e::refuse)},
      // set_up: search the target at once, after failures 0.5 s doubling, at most 30 s; nothing
      // without a target.
      {"set up, no target", at(s::set_up), std::nullopt},
      {"set up", at(s::set_up, [](auto& i) { i.has_target = true; }), step(e::search_target)},
      {"set up after 1 failure",
       at(s::set_up,
          [](auto& i) {
            i.has_target = true;
            i.target_failures = 1;
          }),
       step(e::search_target, 500)},
      {"set up after 3 failures",
       at(s::set_up,
          [](auto& i) {
            i.has_target = true;
            i.target_failures = 3;
          }),
       step(e::search_target, 2000)},
      {"set up after 20 failures",
       at(s::set_up,
          [](auto& i) {
            i.has_target = true;
            i.target_failures = 20;
          }),
       step(e::search_target, 30000)},
      // target_lost: search again after 1, 2, 4 ... s, at most 10 s.
      {"target lost", at(s::target_lost), step(e::search_target, 1000)},
      {"target lost after 2 failures", at(s::target_lost, [](auto& i) { i.target_failures = 2; }),
       step(e::search_target, 4000)},
      {"target lost after 9 failures", at(s::target_lost, [](auto& i) { i.target_failures = 9; }),
       step(e::search_target, 10000)},
      // alert: reset after 60 s.
      {"alert", at(s::alert), step(e::reset, 60000)},
  };
  for (const auto& r : table) {
    const auto got = automatic_choice(r.in);
    ASSERT_EQ(got.has_value(), r.expected.has_value()) << r.what;
    if (!got) continue;
    EXPECT_EQ(to_string(got->instruction), to_string(r.expected->instruction)) << r.what;
    EXPECT_EQ(got->delay.count(), r.expected->delay.count()) << r.what;
  }
}

// The states in which a job runs (or the link is down) wait for the instrument: no instruction.
TEST(AutomaticMode, StatesWhereAJobRunsGiveNothing) {
  for (const auto state : {s::disconnected, s::levelling, s::orienting, s::searching_control_point,
                           s::registering_control_point, s::searching_target, s::tracking})
    EXPECT_FALSE(automatic_choice(at(state, [](auto& i) { i.has_target = true; })).has_value())
        << to_string(state);
}

// Every instruction it gives is one the transition table takes in that state (gave_up is the
// station's own response, also in the table).
TEST(AutomaticMode, EveryChoiceIsATransitionOfTheTable) {
  for (std::size_t k = 0; k < station_state_count; ++k) {
    const auto state = static_cast<station_state>(k);
    for (const bool valid : {false, true}) {
      auto in = at(state, [&](auto& i) {
        i.found_is_valid = valid;
        i.has_target = true;
      });
      const auto got = automatic_choice(in);
      if (!got) continue;
      EXPECT_TRUE(next_state(state, got->instruction).has_value())
          << to_string(got->instruction) << " in " << to_string(state);
    }
  }
}

}  // namespace
}  // namespace gyrorts::service

// state_machine_test.cpp: properties of the transition table, checked over every state and event.
#include "service/station/state_machine.hpp"

#include <gtest/gtest.h>

#include <queue>
#include <set>

namespace gyrorts::service {
namespace {

std::vector<station_state> all_states() {
  std::vector<station_state> out;
  for (std::size_t i = 0; i < station_state_count; ++i)
    out.push_back(static_cast<station_state>(i));
  return out;
}

std::vector<station_event_kind> all_events() {
  std::vector<station_event_kind> out;
  for (std::size_t i = 0; i < station_event_count; ++i)
    out.push_back(static_cast<station_event_kind>(i));
  return out;
}

TEST(StateMachine, NamesRoundTrip) {
  std::set<std::string_view> names;
  for (auto s : all_states()) {
    EXPECT_EQ(parse_state(to_string(s)), s);
    EXPECT_TRUE(names.insert(to_string(s)).second) << to_string(s);
  }
  // Every event counted has a name of its own (a count beyond the last enumerator would show as
  // empty names).
  std::set<std::string_view> event_names;
  for (auto e : all_events()) {
    EXPECT_FALSE(to_string(e).empty()) << "event " << static_cast<int>(e) << " has no name";
    EXPECT_TRUE(event_names.insert(to_string(e)).second) << to_string(e);
  }
  EXPECT_FALSE(parse_state("flying").has_value());
  EXPECT_EQ(parse_instruction("register"), station_event_kind::register_setup);
  EXPECT_EQ(parse_instruction("search_target"), station_event_kind::search_target);
  // Responses are not instructions: the API cannot fake an instrument response.
  EXPECT_FALSE(parse_instruction("found").has_value());
  EXPECT_FALSE(parse_instruction("levelled").has_value());
}

TEST(StateMachine, EveryPairIsEitherInTheTableOrRefused) {
  const auto table = transition_table();
  for (auto s : all_states()) {
    for (auto e : all_events()) {
      std::optional<station_state> expected;
      int rows = 0;
      for (const auto& row : table) {
        if (row.from == s && row.event == e) {
          expected = row.to;
          ++rows;
        }
      }
      EXPECT_LE(rows, 1) << "duplicate row " << to_string(s) << " + " << to_string(e);
      EXPECT_EQ(next_state(s, e), expected) << to_string(s) << " + " << to_string(e);
    }
  }
}

TEST(StateMachine, FollowsThePapersSetUpAndMeasuringStages) {
  using s = station_state;
  using e = station_event_kind;
  struct step {
    e event;
    s expected;
  };
  const std::vector<step> run{
      {e::connected, s::idle},
      {e::level, s::levelling},
      {e::levelled, s::orienting},
      {e::oriented, s::ready_for_control_point},
      {e::search_control_point, s::searching_control_point},
      {e::not_found, s::ready_for_control_point},  // search failed: back to ready
      {e::search_control_point, s::searching_control_point},
      {e::found, s::control_point_found},
      {e::refuse, s::ready_for_control_point},  // not a valid control point
      {e::search_control_point, s::searching_control_point},
      {e::found, s::control_point_found},
      {e::accept, s::registering_control_point},
      {e::registered, s::set_up},
      {e::search_target, s::searching_target},
      {e::found, s::target_found},
      {e::refuse, s::set_up},  // not the target asked for
      {e::search_target, s::searching_target},
      {e::found, s::target_found},
      {e::accept, s::tracking},
      {e::lost, s::searching_target},  // automatic re-acquisition
      {e::gave_up, s::target_lost},
      {e::search_target, s::searching_target},
      {e::found, s::target_found},
      {e::track, s::tracking},
      {e::stop, s::set_up},
      {e::moved, s::levelling},  // the support advanced: set up again
  };
  s state = s::disconnected;
  for (const auto& st : run) {
    const auto next = next_state(state, st.event);
    ASSERT_TRUE(next.has_value()) << to_string(state) << " + " << to_string(st.event);
    EXPECT_EQ(*next, st.expected) << to_string(state) << " + " << to_string(st.event);
    state = *next;
  }
}

TEST(StateMachine, EveryStateIsReachableAndCanBeLeft) {
  std::set<station_state> reached{station_state::disconnected};
  std::queue<station_state> frontier;
  frontier.push(station_state::disconnected);
  while (!frontier.empty()) {
    const auto s = frontier.front();
    frontier.pop();
    for (const auto& row : transition_table())
      if (row.from == s && reached.insert(row.to).second) frontier.push(row.to);
  }
  EXPECT_EQ(reached.size(), station_state_count);
  for (auto s : all_states()) {
    if (s == station_state::disconnected) continue;
    EXPECT_EQ(next_state(s, station_event_kind::link_lost), station_state::disconnected)
        << to_string(s);
    EXPECT_EQ(next_state(s, station_event_kind::reset),
              s == station_state::idle ? std::nullopt : std::optional{station_state::idle})
        << to_string(s);
  }
}

TEST(StateMachine, InstructionsNotValidWhileTheInstrumentIsBusy) {
  // While an operation runs only stop, reset (and link loss) may interrupt it.
  for (auto busy : {station_state::levelling, station_state::orienting,
                    station_state::registering_control_point}) {
    for (auto e : all_events()) {
      if (!is_instruction(e) || e == station_event_kind::reset) continue;
      EXPECT_FALSE(next_state(busy, e).has_value()) << to_string(busy) << " + " << to_string(e);
    }
  }
}

}  // namespace
}  // namespace gyrorts::service

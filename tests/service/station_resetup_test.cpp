// station_resetup_test.cpp: a station with a gyro and two control points set up again after a move.
#include "tests/service/station_rig.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>

namespace gyrorts::test {
namespace {

using st = service::station_state;
using std::chrono::milliseconds;

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

std::size_t count_calls(const station_rig& r, const std::string& name) {
  return static_cast<std::size_t>(std::count(r.script->calls.begin(), r.script->calls.end(), name));
}

// The reason of the latest state change caused by the response `oriented` (it says why the gyro
// ran or did not), or "" when none.
std::string last_oriented(const station_rig& r) {
  for (auto it = r.events.rbegin(); it != r.events.rend(); ++it)
    if (it->type == service::station_event::kind::state_change &&
        it->reason.rfind("oriented", 0) == 0)
      return it->reason;
  return {};
}

// A station with a gyro and a levelling device on CP1 and CP2, a free station, in automatic mode.
void configure(station_rig& r) {
  r.config.setup_method = "free_station";
  r.config.control_points = {"CP1", "CP2"};
  r.config.automatic = true;
}

// Starts, waits for the first set-up and tracking, then moves the support (the instruction
// `moved`) and waits for the second set-up.
void first_then_moved(station_rig& r) {
  r.start();
  ASSERT_TRUE(r.reach(st::tracking, milliseconds(10000))) << joined(r.transitions());
  ASSERT_EQ(r.setups.size(), 1u);
  ASSERT_TRUE(r.command("moved"));
  ASSERT_TRUE(r.run_until([&] { return r.setups.size() >= 2; }, milliseconds(10000)))
      << joined(r.transitions());
}

TEST(StationResetup, AfterAMoveTheControlPointsOrientItWithoutANorthSeek) {
  station_rig r;
  configure(r);
  first_then_moved(r);
  // The first set-up after the start ran the gyro; the one after the move did not, nor did it
  // level with the device: the compensator takes the unchanged tilt.
  EXPECT_EQ(count_calls(r, "north_seek"), 1u);
  EXPECT_EQ(count_calls(r, "level"), 1u);
  EXPECT_EQ(r.setups[0].method, "free_station_gyro");
  EXPECT_EQ(r.setups[1].method, "free_station");
  EXPECT_NE(last_oriented(r).find("no north seek"), std::string::npos) << joined(r.transitions());
  // The world is noise-free: the station as it is, from the control points alone.
  EXPECT_NEAR(r.setups[1].northing, 5000.0, 1e-3);
  EXPECT_NEAR(r.setups[1].easting, 3000.0, 1e-3);
  ASSERT_TRUE(r.reach(st::tracking, milliseconds(10000))) << joined(r.transitions());
}

TEST(StationResetup, NorthSeekAlwaysRunsTheGyroAfterAMove) {
  station_rig r;
  configure(r);
  r.config.resetup.north_seek = "always";
  first_then_moved(r);
  EXPECT_EQ(count_calls(r, "north_seek"), 2u);
  EXPECT_EQ(r.setups[1].method, "free_station_gyro");
  EXPECT_NE(last_oriented(r).find("\"always\""), std::string::npos) << joined(r.transitions());
}

TEST(StationResetup, EverySecondSetUpIsAScheduledCheck) {
  station_rig r;
  configure(r);
  r.config.resetup.gyro_check_every_setups = 2;
  first_then_moved(r);
  // One set-up in two runs the gyro: set-up 1 (the first) did, set-up 2 does not, set-up 3 does.
  EXPECT_EQ(count_calls(r, "north_seek"), 1u);
  ASSERT_TRUE(r.reach(st::tracking, milliseconds(10000))) << joined(r.transitions());
  ASSERT_TRUE(r.command("moved"));
  ASSERT_TRUE(r.run_until([&] { return r.setups.size() >= 3; }, milliseconds(10000)))
      << joined(r.transitions());
  EXPECT_EQ(count_calls(r, "north_seek"), 2u);
  EXPECT_EQ(r.setups[2].method, "free_station_gyro");
  EXPECT_NE(last_oriented(r).find("every 2 set-ups"), std::string::npos) << joined(r.transitions());
}

// Only one of the two control points can be seen after the move: without the gyro the set-up
// cannot be made, so the station runs the north seek and sets up by backsight on the one found.
TEST(StationResetup, ControlPointsThatDoNotSufficeFallBackToTheGyro) {
  station_rig r;
  configure(r);
  r.config.setup_method = "backsight";  // with the gyro, one control point suffices
  r.start();
  ASSERT_TRUE(r.reach(st::tracking, milliseconds(10000))) << joined(r.transitions());
  ASSERT_EQ(r.setups.size(), 1u);
  EXPECT_EQ(r.setups[0].method, "backsight");
  auto& prisms = r.script->prisms;
  prisms.erase(std::remove_if(prisms.begin(), prisms.end(),
                              [](const fake_prism& p) { return p.id == "CP2"; }),
               prisms.end());
  ASSERT_TRUE(r.command("moved"));
  ASSERT_TRUE(r.run_until([&] { return r.setups.size() >= 2; }, milliseconds(20000)))
      << joined(r.transitions());
  EXPECT_EQ(count_calls(r, "north_seek"), 2u);
  EXPECT_TRUE(r.saw_transition("ready_for_control_point", "orient", "orienting"))
      << joined(r.transitions());
  EXPECT_NE(last_oriented(r).find("did not suffice"), std::string::npos) << joined(r.transitions());
  EXPECT_EQ(r.setups[1].method, "backsight");
  EXPECT_NEAR(r.setups[1].northing, 5000.0, 1e-3);
  EXPECT_NEAR(r.setups[1].easting, 3000.0, 1e-3);
}

// A tilt beyond the compensator's range after a move: the levelling device runs.
TEST(StationResetup, ATiltBeyondTheCompensatorAfterAMoveRunsTheLevellingDevice) {
  station_rig r;
  configure(r);
  r.start();
  ASSERT_TRUE(r.reach(st::tracking, milliseconds(10000))) << joined(r.transitions());
  r.script->cross_tilt = r.script->compensator_range * 2.0;
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("tracking", "levelling"); }))
      << joined(r.transitions());
  ASSERT_TRUE(r.run_until([&] { return r.setups.size() >= 2; }, milliseconds(10000)))
      << joined(r.transitions());
  EXPECT_EQ(count_calls(r, "level"), 2u);
  EXPECT_EQ(count_calls(r, "north_seek"), 1u);
}

}  // namespace
}  // namespace gyrorts::test

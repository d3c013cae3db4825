// station_test.cpp: the real station over the scripted instrument: set-up, tracking, the faults
// (link loss, timeouts, busy, reboot, tilt jump, a hidden prism) and degenerate sights, in
// milliseconds of scene time and without a socket.
#include "tests/service/station_rig.hpp"

#include "geo/angles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>

namespace gyrorts::test {
namespace {

using service::station_state;
using st = service::station_state;

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// Connects and sets up by the backsight on CP1, by instructions as an operator gives them.
void set_up(station_rig& r) {
  ASSERT_TRUE(r.reach(st::idle)) << joined(r.transitions());
  ASSERT_TRUE(r.command("level"));
  ASSERT_TRUE(r.reach(st::ready_for_control_point)) << joined(r.transitions());
  ASSERT_TRUE(r.command("search_control_point"));
  ASSERT_TRUE(r.reach(st::control_point_found)) << joined(r.transitions());
  ASSERT_TRUE(r.command("accept"));
  ASSERT_TRUE(r.reach(st::set_up)) << joined(r.transitions());
}

void track(station_rig& r) {
  set_up(r);
  ASSERT_TRUE(r.command("search_target"));
  ASSERT_TRUE(r.reach(st::target_found)) << joined(r.transitions());
  ASSERT_TRUE(r.command("track"));
  ASSERT_TRUE(r.reach(st::tracking)) << joined(r.transitions());
}

TEST(Station, SetsUpByBacksightAndTracksThePrismWhereItIs) {
  station_rig r;
  r.start();
  track(r);
  const auto before = r.fixes.size();
  ASSERT_TRUE(r.run_until([&] { return r.fixes.size() >= before + 5; }));
  // The world is noise-free: the fix is the prism's mark, to the millimetre.
  const auto& f = r.fixes.back();
  EXPECT_EQ(f.target, "face-1");
  EXPECT_NEAR(f.position.northing, 5040.0, 1e-3);
  EXPECT_NEAR(f.position.easting, 3000.0, 1e-3);
  EXPECT_NEAR(f.position.height, -300.5, 1e-3);
  ASSERT_EQ(r.setups.size(), 1u);
  // The prism moves along the face; the fixes follow it.
  r.script->prism("face-1")->mark.easting = 3012.5;
  ASSERT_TRUE(
      r.run_until([&] { return std::abs(r.fixes.back().position.easting - 3012.5) < 1e-3; }));
  ASSERT_TRUE(r.command("stop"));
  EXPECT_EQ(r.state(), st::set_up);
  for (std::size_t i = 1; i < r.fixes.size(); ++i) EXPECT_GT(r.fixes[i].seq, r.fixes[i - 1].seq);
}

TEST(Station, AFreeStationOverTwoControlPointsSolvesTheStation) {
  station_rig r;
  r.config.setup_method = "free_station";
  r.config.control_points = {"CP1", "CP2"};
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  ASSERT_TRUE(r.command("level"));
  for (const char* cp : {"CP1", "CP2"}) {
    ASSERT_TRUE(r.reach(st::ready_for_control_point)) << cp << "\n" << joined(r.transitions());
    ASSERT_TRUE(r.command("search_control_point"));
    ASSERT_TRUE(r.reach(st::control_point_found)) << cp << "\n" << joined(r.transitions());
    ASSERT_TRUE(r.command("accept"));
    ASSERT_TRUE(r.run_until([&] { return r.state() != st::registering_control_point; }));
  }
  ASSERT_TRUE(r.reach(st::set_up)) << joined(r.transitions());
  ASSERT_EQ(r.setups.size(), 1u);
}

// Two control points on one mark do not determine a station. The set-up is refused with the
// reason and the station waits for the next instruction: it never stays in
// registering_control_point (where no job would be left to notice anything).
TEST(Station, ARegistrationOverTwoControlPointsOnOneMarkIsRefusedWithTheReason) {
  station_rig r;
  r.config.setup_method = "free_station";
  r.config.control_points = {"CP1", "CP2"};
  r.items->control_points[1].northing = r.items->control_points[0].northing;
  r.items->control_points[1].easting = r.items->control_points[0].easting;
  r.items->control_points[1].height = r.items->control_points[0].height;
  r.script->prisms.erase(r.script->prisms.begin() + 1);  // only CP1's prism is there
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  ASSERT_TRUE(r.command("level"));
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(r.reach(st::ready_for_control_point)) << joined(r.transitions());
    ASSERT_TRUE(r.command("search_control_point"));
    ASSERT_TRUE(r.reach(st::control_point_found)) << joined(r.transitions());
    ASSERT_TRUE(r.command("accept"));
    ASSERT_TRUE(r.run_until([&] { return r.state() != st::registering_control_point; }))
        << "stuck registering:\n"
        << joined(r.transitions());
  }
  EXPECT_EQ(r.state(), st::ready_for_control_point);
  const auto* refusal = r.last_change_to("ready_for_control_point");
  ASSERT_NE(refusal, nullptr);
  EXPECT_NE(refusal->reason.find("register_failed"), std::string::npos) << refusal->reason;
  EXPECT_NE(refusal->reason.find("too close together"), std::string::npos) << refusal->reason;
  EXPECT_TRUE(r.setups.empty());
  // The station can be instructed again: it starts the sights afresh.
  EXPECT_TRUE(r.command("search_control_point"));
  EXPECT_TRUE(r.reach(st::control_point_found));
}

TEST(Station, ALinkLostWhileTrackingReconnects) {
  station_rig r;
  r.start();
  track(r);
  r.script->fail_next["measure"] = {fake_errc::link_down};
  ASSERT_TRUE(r.reach(st::idle)) << joined(r.transitions());
  EXPECT_TRUE(r.saw_transition("tracking", "disconnected"));
  EXPECT_TRUE(r.saw_transition("disconnected", "idle"));
  // The set-up is kept; reconnecting asks for the identity again.
  EXPECT_GE(std::count(r.script->calls.begin(), r.script->calls.end(), "connect"), 2);
}

TEST(Station, AnUnansweredRequestIsALostLink) {
  station_rig r;
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  r.script->fail_next["north_seek"] = {fake_errc::no_answer};
  ASSERT_TRUE(r.command("level"));
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("orienting", "disconnected"); }))
      << joined(r.transitions());
  EXPECT_TRUE(r.reach(st::idle));
}

TEST(Station, ABusyInstrumentFailsTheStepAndKeepsTheLink) {
  station_rig r;
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  r.script->fail_next["level"] = {fake_errc::busy};
  ASSERT_TRUE(r.command("level"));
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("levelling", "idle"); }))
      << joined(r.transitions());
  EXPECT_FALSE(r.saw_transition("levelling", "disconnected"));
  EXPECT_TRUE(r.script->connected);
  // Asked again, it levels.
  ASSERT_TRUE(r.command("level"));
  EXPECT_TRUE(r.reach(st::ready_for_control_point)) << joined(r.transitions());
}

TEST(Station, ATiltOutsideTheCompensatorRangeFailsLevelling) {
  station_rig r;
  r.script->level_ok = false;
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  ASSERT_TRUE(r.command("level"));
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("levelling", "idle"); }));
  const auto* back = r.last_change_to("idle");
  ASSERT_NE(back, nullptr);
  EXPECT_NE(back->reason.find("level_failed"), std::string::npos) << back->reason;
}

TEST(Station, AFailedNorthSeekGoesBackToIdle) {
  station_rig r;
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  r.script->fail_next["north_seek"] = {fake_errc::failed};
  ASSERT_TRUE(r.command("level"));
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("orienting", "idle"); }))
      << joined(r.transitions());
}

TEST(Station, AControlPointNotFoundAndARefusedOneWaitForTheNextInstruction) {
  station_rig r;
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  ASSERT_TRUE(r.command("level"));
  ASSERT_TRUE(r.reach(st::ready_for_control_point));
  r.script->prism("CP1")->hidden = true;
  ASSERT_TRUE(r.command("search_control_point"));
  ASSERT_TRUE(r.run_until(
      [&] { return r.saw_transition("searching_control_point", "ready_for_control_point"); }));
  r.script->prism("CP1")->hidden = false;
  ASSERT_TRUE(r.command("search_control_point"));
  ASSERT_TRUE(r.reach(st::control_point_found));
  ASSERT_TRUE(r.command("refuse"));
  EXPECT_TRUE(r.reach(st::ready_for_control_point));
  // Accept is refused when nothing valid was found; the state is unchanged.
  EXPECT_FALSE(r.command("accept"));
  EXPECT_EQ(r.state(), st::ready_for_control_point);
}

TEST(Station, ATiltJumpWhileTrackingMeansTheSupportMovedAndSetsUpAgain) {
  station_rig r;
  r.start();
  track(r);
  r.script->cross_tilt += geo::arcsec_to_rad(r.config.tilt_jump_arcsec + 30.0);
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("tracking", "levelling"); }))
      << joined(r.transitions());
  // Levelling again and orienting lead to the control points; the set-up was forgotten.
  ASSERT_TRUE(r.reach(st::ready_for_control_point));
  EXPECT_FALSE(r.station->view().setup.has_value());
}

TEST(Station, ARebootWhileTrackingReconnectsAndSetsUpAgain) {
  station_rig r;
  r.start();
  track(r);
  ++r.script->restarts;
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("tracking", "disconnected"); }))
      << joined(r.transitions());
  EXPECT_TRUE(r.reach(st::idle));
}

TEST(Station, AHiddenPrismIsLostSearchedAndGivenUpThenFoundWherePredicted) {
  station_rig r;
  r.start();
  track(r);
  ASSERT_TRUE(r.run_until([&] { return r.fixes.size() >= 3; }));
  r.script->prism("face-1")->hidden = true;
  ASSERT_TRUE(r.reach(st::target_lost)) << joined(r.transitions());
  EXPECT_TRUE(r.saw_transition("tracking", "searching_target"));
  EXPECT_TRUE(r.saw_transition("searching_target", "target_lost"));
  // The four searches of the plan, in order, after the loss: the ATR search at the prediction, the
  // PowerSearch there in its distance band, the configured window, the corridor.
  const auto& calls = r.script->calls;
  const auto lost_at = std::find(calls.rbegin(), calls.rend(), "stop_tracking");
  ASSERT_NE(lost_at, calls.rend());
  std::vector<std::string> searches;
  std::copy_if(lost_at.base(), calls.end(), std::back_inserter(searches),
               [](const std::string& c) { return c == "search" || c == "power_search"; });
  EXPECT_EQ(searches,
            (std::vector<std::string>{"search", "power_search", "search", "power_search"}))
      << joined(searches);

  r.script->prism("face-1")->hidden = false;
  ASSERT_TRUE(r.command("search_target"));
  ASSERT_TRUE(r.reach(st::target_found)) << joined(r.transitions());
  const auto* found = r.last_change_to("target_found");
  ASSERT_NE(found, nullptr);
  EXPECT_NE(found->reason.find("found by prediction"), std::string::npos) << found->reason;
}

TEST(Station, ATargetNowhereToBeFoundGoesBackToSetUp) {
  station_rig r;
  r.start();
  set_up(r);
  r.script->prism("face-1")->hidden = true;
  ASSERT_TRUE(r.command("search_target"));
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("searching_target", "set_up"); }))
      << joined(r.transitions());
}

TEST(Station, TwoPrismsInTheWindowAreNotTakenForTheTarget) {
  station_rig r;
  r.start();
  set_up(r);
  // A second prism 0.5 m beside the target: every search sees two.
  r.script->prisms.push_back({"other", {5040.0, 3000.5, -300.5}, 0.3});
  ASSERT_TRUE(r.command("search_target"));
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("searching_target", "set_up"); }))
      << joined(r.transitions());
  EXPECT_EQ(r.state(), st::set_up);
}

TEST(Station, AnInstrumentThatCannotBeReachedStaysDisconnectedAndSaysSo) {
  station_rig r;
  r.script->refuse_connect = true;
  r.start();
  ASSERT_TRUE(r.run_until([&] {
    return std::any_of(r.events.begin(), r.events.end(), [](const service::station_event& e) {
      return e.type == service::station_event::kind::fault &&
             e.reason.find("cannot connect") != std::string::npos;
    });
  }));
  EXPECT_EQ(r.state(), st::disconnected);
  r.script->refuse_connect = false;
  EXPECT_TRUE(r.reach(st::idle));
}

// An instrument that reports no ATR in its device configuration cannot search or track: the
// station says so once and stays disconnected; the same instrument with an ATR connects.
TEST(Station, AnInstrumentWithoutATRIsRefusedAtConnect) {
  station_rig r;
  r.script->device_options = 0x4;  // motorised, no ATR
  r.start();
  ASSERT_TRUE(r.run_until([&] {
    return std::any_of(r.events.begin(), r.events.end(), [](const service::station_event& e) {
      return e.type == service::station_event::kind::fault &&
             e.reason.find("reports no ATR (CSV_GetDeviceConfig)") != std::string::npos;
    });
  }));
  EXPECT_EQ(r.state(), st::disconnected);
  r.script->device_options = 0x80C;
  EXPECT_TRUE(r.reach(st::idle, std::chrono::milliseconds(15000))) << joined(r.transitions());
}

TEST(Station, TheAutomaticModeSetsUpAndTracksWithoutAnOperator) {
  station_rig r;
  r.config.automatic = true;
  r.start();
  ASSERT_TRUE(r.reach(st::tracking, std::chrono::milliseconds(10000))) << joined(r.transitions());
  ASSERT_TRUE(r.run_until([&] { return !r.fixes.empty(); }));
  for (const auto& e : r.events)
    if (e.type == service::station_event::kind::command) EXPECT_EQ(e.role, "auto") << e.reason;
}

// A station without a target in its configuration, set up in automatic mode, says once (an event,
// and its view while it waits) that it has no target to search; an instruction with a target ends
// the wait.
TEST(Station, AStationWithoutTargetsSaysOnceThatItHasNoTargetToSearch) {
  station_rig r;
  r.config.targets.clear();
  r.config.automatic = true;
  r.start();
  ASSERT_TRUE(r.reach(st::set_up)) << joined(r.transitions());
  const auto notes = [&] {
    return std::count_if(r.events.begin(), r.events.end(), [](const service::station_event& e) {
      return e.type == service::station_event::kind::fault &&
             e.reason.find("no target to search") != std::string::npos;
    });
  };
  ASSERT_TRUE(r.run_until([&] { return notes() == 1; }));
  EXPECT_NE(r.station->view().attention.find("no target to search"), std::string::npos);
  // Waiting longer, and setting up again, says nothing more.
  ASSERT_TRUE(r.command("moved"));
  ASSERT_TRUE(r.reach(st::set_up, std::chrono::milliseconds(10000))) << joined(r.transitions());
  r.run_until([] { return false; }, std::chrono::milliseconds(100));
  EXPECT_EQ(notes(), 1);
  ASSERT_TRUE(r.command("search_target", std::string("face-1")));
  ASSERT_TRUE(r.run_until([&] { return r.state() != st::searching_target; }));
  EXPECT_TRUE(r.station->view().attention.empty());
}

// Shutdown cancels the job in progress instead of waiting for it: a search that would take a minute
// ends at once, and shutdown returns with it.
TEST(Station, ShutdownCancelsASearchInProgressAndReturnsWhenTheJobHasEnded) {
  station_rig r;
  r.start();
  set_up(r);
  r.script->takes["search"] = std::chrono::seconds(60);
  ASSERT_TRUE(r.command("search_target"));
  const auto searching = [&] {
    return std::find(r.script->calls.begin(), r.script->calls.end(), "search") !=
           r.script->calls.end();
  };
  ASSERT_TRUE(r.run_until([&] { return r.state() == st::searching_target && searching(); }));
  const auto asked = std::chrono::steady_clock::now();
  ASSERT_TRUE(r.shutdown());
  const auto took = std::chrono::steady_clock::now() - asked;
  EXPECT_LT(took, r.script->takes["search"]) << "shutdown waited for the search";
  EXPECT_NE(std::find(r.script->calls.begin(), r.script->calls.end(), "search cancelled"),
            r.script->calls.end());
  EXPECT_FALSE(r.script->connected);
  // A job ended by shutdown is not a fault.
  for (const auto& e : r.events)
    if (e.type == service::station_event::kind::fault) ADD_FAILURE() << e.reason;
  std::printf("shutdown with a search in progress took %.3f ms\n",
              std::chrono::duration<double, std::milli>(took).count());
}

// The state changes with their reasons, for a failure's message.
std::string reasons(const station_rig& r) {
  std::string out;
  for (const auto& e : r.events) out += e.from_state + " -> " + e.state + ": " + e.reason + "\n";
  return out;
}

// Without a gyro the station orients from its two control points: it looks for the first round
// the horizon (PowerSearch sectors with the expected distance band, or ATR windows), for the
// second where the first's orientation says, and solves a free station without a gyro.
void set_up_without_gyro(station_rig& r) {
  ASSERT_TRUE(r.reach(st::idle)) << joined(r.transitions());
  ASSERT_TRUE(r.command("level"));
  for (const char* cp : {"CP1", "CP2"}) {
    ASSERT_TRUE(r.reach(st::ready_for_control_point)) << cp << "\n" << joined(r.transitions());
    ASSERT_TRUE(r.command("search_control_point"));
    ASSERT_TRUE(r.reach(st::control_point_found)) << cp << "\n" << reasons(r);
    ASSERT_TRUE(r.command("accept"));
    ASSERT_TRUE(r.run_until([&] { return r.state() != st::registering_control_point; }));
  }
  ASSERT_TRUE(r.reach(st::set_up)) << reasons(r);
}

TEST(Station, WithoutAGyroItOrientsFromTwoControlPoints) {
  for (const bool power_search : {true, false}) {
    station_rig r;
    r.script->has = {false, false, power_search};
    r.config.control_points = {"CP1", "CP2"};  // setup_method stays "backsight": it needs a gyro
    r.start();
    set_up_without_gyro(r);
    ASSERT_EQ(r.setups.size(), 1u);
    const auto& s = r.setups.front();
    EXPECT_EQ(s.method, "free_station");
    // The world is noise-free: the station and its circle's orientation as they are.
    EXPECT_NEAR(s.northing, 5000.0, 1e-3);
    EXPECT_NEAR(s.easting, 3000.0, 1e-3);
    EXPECT_NEAR(s.height, -300.0, 1e-3);
    EXPECT_NEAR(geo::angle_difference(s.omega, geo::deg_to_rad(30.0)), 0.0, 1e-7);
    const auto& calls = r.script->calls;
    EXPECT_EQ(std::count(calls.begin(), calls.end(), "north_seek"), 0);
    EXPECT_EQ(std::count(calls.begin(), calls.end(), "level"), 0);
    EXPECT_EQ(std::count(calls.begin(), calls.end(), "read_compensator"), 1);
    EXPECT_EQ(std::count(calls.begin(), calls.end(), "power_search") > 0, power_search);
    const auto* oriented = r.last_change_to("ready_for_control_point");
    ASSERT_NE(oriented, nullptr);
    const auto view = r.station->view();
    ASSERT_TRUE(view.capabilities);
    EXPECT_FALSE(view.capabilities->gyro);
    EXPECT_FALSE(view.capabilities->levelling_device);
    EXPECT_EQ(view.capabilities->power_search, power_search);
  }
}

TEST(Station, ConnectSaysWhatTheInstrumentHasAndWhatTheConfigurationInsistsOn) {
  station_rig r;
  r.script->has = {false, true, false};
  r.config.gyro = "geocom-extension";
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  const auto* connected = r.last_change_to("idle");
  ASSERT_NE(connected, nullptr);
  EXPECT_NE(connected->reason.find("gyro: yes (configured), levelling: levelling device (found), "
                                   "PowerSearch: no"),
            std::string::npos)
      << connected->reason;
  EXPECT_NE(connected->reason.find("the gyro is configured but the instrument answers that it "
                                   "has none"),
            std::string::npos)
      << connected->reason;
  const auto view = r.station->view();
  ASSERT_TRUE(view.capabilities);
  EXPECT_TRUE(view.capabilities->gyro);  // the configuration's choice
}

TEST(Station, WithoutALevellingDeviceATiltBeyondTheCompensatorNeedsAPerson) {
  station_rig r;
  r.script->has.levelling_device = false;
  r.script->cross_tilt = geo::arcsec_to_rad(300.0);
  r.script->length_tilt = geo::arcsec_to_rad(-20.0);
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  ASSERT_TRUE(r.command("level"));
  ASSERT_TRUE(r.reach(st::alert)) << joined(r.transitions());
  const auto* alert = r.last_change_to("alert");
  ASSERT_NE(alert, nullptr);
  EXPECT_NE(alert->reason.find("tilt 300.0\" x -20.0\" is outside the compensator's range of "
                               "240\""),
            std::string::npos)
      << alert->reason;
  // Levelled by hand, then "level": the set-up goes on.
  r.script->cross_tilt = geo::arcsec_to_rad(30.0);
  ASSERT_TRUE(r.command("level"));
  ASSERT_TRUE(r.reach(st::ready_for_control_point)) << joined(r.transitions());
  EXPECT_TRUE(r.saw_transition("alert", "levelling"));
  EXPECT_EQ(std::count(r.script->calls.begin(), r.script->calls.end(), "level"), 0);
}

}  // namespace
}  // namespace gyrorts::test

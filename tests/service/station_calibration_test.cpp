// station_calibration_test.cpp: the gyro calibration workflow on the real station over the
// scripted instrument: where it is refused, what it stores, and which constant set-ups use.
#include "geo/angles.hpp"
#include "tests/service/station_rig.hpp"

#include <gtest/gtest.h>

namespace gyrorts::test {
namespace {

using st = service::station_state;

// Manual mode, a free station on CP1 and CP2, set up.
bool set_up_free_station(station_rig& r) {
  r.config.setup_method = "free_station";
  r.config.control_points = {"CP1", "CP2"};
  r.start();
  return r.reach(st::idle) && r.command("level").has_value() &&
         r.reach(st::ready_for_control_point) && r.command("search_control_point").has_value() &&
         r.reach(st::control_point_found) && r.command("accept").has_value() && r.run_until([&] {
           return r.saw_transition("registering_control_point", "ready_for_control_point");
         }) &&
         r.command("search_control_point").has_value() && r.reach(st::control_point_found) &&
         r.command("accept").has_value() && r.reach(st::set_up);
}

TEST(StationCalibration, ABacksightOnOneControlPointIsNotOrientedFromControlPoints) {
  station_rig r;
  r.start();
  ASSERT_TRUE(r.reach(st::idle));
  // Not in idle.
  auto refused = r.calibrate(5);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error().code, service::make_error_code(service::errc::invalid_in_state));
  EXPECT_NE(refused.error().message.find("idle"), std::string::npos) << refused.error().message;
  ASSERT_TRUE(r.command("level").has_value());
  ASSERT_TRUE(r.reach(st::ready_for_control_point));
  ASSERT_TRUE(r.command("search_control_point").has_value());
  ASSERT_TRUE(r.reach(st::control_point_found));
  ASSERT_TRUE(r.command("accept").has_value());
  ASSERT_TRUE(r.reach(st::set_up));
  refused = r.calibrate(5);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error().code, service::make_error_code(service::errc::invalid_in_state));
  EXPECT_NE(refused.error().message.find("free station on two control points"), std::string::npos)
      << refused.error().message;
  EXPECT_EQ(r.state(), st::set_up);
  // As an instruction by name it is refused too: it needs a number of runs.
  const auto by_name = r.command("calibrate_gyro");
  ASSERT_FALSE(by_name.has_value());
  EXPECT_NE(by_name.error().message.find("gyro_calibrations"), std::string::npos);
}

TEST(StationCalibration, RunsAreStoredThenTheStationTracksAgainAndUsesAnAcceptedConstant) {
  station_rig r;
  // The gyro reads 12" too little: the constant is +12" (the rig's convergence is 0).
  r.script->gyro_error = geo::arcsec_to_rad(-12.0);
  // The set-up after the move below runs the north seek (by default it would orient from the
  // two control points alone), so that it shows the constant it uses.
  r.config.resetup.north_seek = "always";
  ASSERT_TRUE(set_up_free_station(r));
  ASSERT_TRUE(r.command("search_target", "face-1").has_value());
  ASSERT_TRUE(r.reach(st::target_found));
  ASSERT_TRUE(r.command("track").has_value());
  ASSERT_TRUE(r.reach(st::tracking));

  r.script->takes["north_seek"] = std::chrono::milliseconds(20);
  EXPECT_FALSE(r.calibrate(1).has_value());
  EXPECT_FALSE(r.calibrate(51).has_value());
  const auto started = r.calibrate(3);
  ASSERT_TRUE(started.has_value()) << started.error().message;
  EXPECT_EQ(*started, "calibrating_gyro");
  EXPECT_EQ(r.state(), st::calibrating_gyro);
  const auto again = r.calibrate(3);
  ASSERT_FALSE(again.has_value());
  EXPECT_EQ(again.error().code, service::make_error_code(service::errc::invalid_in_state));
  ASSERT_TRUE(r.run_until([&] { return r.saw_transition("calibrating_gyro", "set_up"); }));
  ASSERT_EQ(r.calibrations.size(), 1u);
  const auto& c = r.calibrations[0];
  EXPECT_EQ(c.station, "rts-1");
  EXPECT_EQ(c.serial, "1");
  EXPECT_EQ(c.by, "test");
  EXPECT_EQ(c.result.runs.size(), 3u);
  // Every run alike: the constant exactly, no scatter. The free station's own omega is the
  // rig's truth up to its rounding.
  EXPECT_NEAR(geo::rad_to_arcsec(c.result.gyro_constant), 12.0, 0.05);
  EXPECT_NEAR(geo::rad_to_arcsec(c.result.sigma_mean), 0.0, 1e-6);
  EXPECT_TRUE(c.result.passed());
  EXPECT_NEAR(c.at.omega, r.script->omega, geo::arcsec_to_rad(0.05));
  // Having tracked, it searches its target again (manual mode: the prism found waits).
  ASSERT_TRUE(r.reach(st::target_found));
  EXPECT_TRUE(r.saw_transition("set_up", "searching_target"));

  // The set-ups so far used the configured constant; after an accept the next one uses it.
  ASSERT_FALSE(r.setups.empty());
  EXPECT_EQ(r.setups.back().gyro_calibration, 0);
  r.accepted = service::records::accepted_gyro_constant{1, c.result.gyro_constant};
  const auto before = r.setups.size();
  ASSERT_TRUE(r.command("moved").has_value());
  ASSERT_TRUE(r.reach(st::ready_for_control_point));
  ASSERT_TRUE(r.command("search_control_point").has_value());
  ASSERT_TRUE(r.reach(st::control_point_found));
  ASSERT_TRUE(r.command("accept").has_value());
  ASSERT_TRUE(r.run_until([&] { return r.entries("ready_for_control_point") >= 4; }));
  ASSERT_TRUE(r.command("search_control_point").has_value());
  ASSERT_TRUE(r.reach(st::control_point_found));
  ASSERT_TRUE(r.command("accept").has_value());
  ASSERT_TRUE(r.reach(st::set_up));
  ASSERT_EQ(r.setups.size(), before + 1);
  EXPECT_EQ(r.setups.back().gyro_calibration, 1);
  EXPECT_NEAR(geo::rad_to_arcsec(r.setups.back().gyro_constant), 12.0, 0.05);
}

TEST(StationCalibration, AStopMidwayStoresNothing) {
  station_rig r;
  ASSERT_TRUE(set_up_free_station(r));
  r.script->takes["north_seek"] = std::chrono::minutes(10);
  ASSERT_TRUE(r.calibrate(5).has_value());
  ASSERT_TRUE(r.reach(st::calibrating_gyro));
  ASSERT_EQ(r.station->view().calibration.value_or(service::calibration_progress{}).runs, 5);
  ASSERT_TRUE(r.command("stop").has_value());
  ASSERT_TRUE(r.reach(st::set_up));
  EXPECT_TRUE(r.calibrations.empty());
  EXPECT_FALSE(r.station->view().calibration.has_value());
  bool said = false;
  ASSERT_TRUE(r.run_until([&] {
    for (const auto& e : r.events)
      if (e.reason.find("gyro calibration abandoned after 0 of 5 runs") != std::string::npos)
        said = true;
    return said;
  }));
}

}  // namespace
}  // namespace gyrorts::test

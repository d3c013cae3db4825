// sim_fault_test.cpp: every fault of the control endpoint, and an occlusion, as the project's
// client sees them: drop -> EOF, stall -> timeout, garbage -> rejected lines, reboot -> busy then
// lost lock and set-up, support advance -> tilt jump, occlusion -> angles only and no lock.
#include "drivers/geocom/rpc_com.hpp"
#include "drivers/geocom/rpc_tmc.hpp"
#include "drivers/sim/scene.hpp"
#include "sim_integration_support.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace gyrorts::sim {
namespace {

using namespace std::chrono_literals;
using test::client;

auto null_call(client& c, std::chrono::milliseconds timeout) {
  return c(c.instrument.client().call(geocom::com_null_proc_request(), timeout));
}

TEST(SimFaults, EachFaultAsAnInstrumentWouldShowIt) {
  const auto dir = test::scratch_dir("faults");
  test::sim_process sim({"--scene", test::shipped_scene("paper-2023.json"), "--listen",
                         "127.0.0.1:0", "--control", "127.0.0.1:0"},
                        dir + "/stderr.txt");
  ASSERT_NE(sim.geocom_port(), 0) << sim.start_line();
  const auto control = sim.control_port();
  client c(test::client_config(sim.geocom_port()));
  ASSERT_TRUE(c(c.instrument.connect()));
  ASSERT_TRUE(null_call(c, 1s));

  // Drop: the client reads EOF (link down); the next call reconnects.
  EXPECT_EQ(test::http(control, "POST", "/fault/drop").body["dropped"], true);
  auto r = null_call(c, 1s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), geocom::client_errc::link_down);
  EXPECT_TRUE(null_call(c, 1s));
  EXPECT_EQ(test::http(control, "GET", "/status").body["connections"], 2);

  // Stall: no reply in time; the late reply is discarded as stale.
  ASSERT_EQ(test::http(control, "POST", "/fault/stall", R"({"seconds": 1.5})").status, 200);
  r = null_call(c, 300ms);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), geocom::client_errc::timeout);
  std::this_thread::sleep_for(1500ms);
  EXPECT_TRUE(null_call(c, 1s));
  EXPECT_GE(c.instrument.client().stale_discarded(), 1u);

  // Garbage in place of a reply: the framed line does not parse; no reply comes.
  auto rejected = c.instrument.client().lines_rejected();
  ASSERT_EQ(test::http(control, "POST", "/fault/garbage", R"({"mode": "line"})").status, 200);
  r = null_call(c, 500ms);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), geocom::client_errc::timeout);
  EXPECT_GT(c.instrument.client().lines_rejected(), rejected);
  // Line noise before a reply is skipped by the framer; an over-long line is refused, bounded.
  rejected = c.instrument.client().lines_rejected();
  ASSERT_EQ(test::http(control, "POST", "/fault/garbage", R"({"mode": "noise"})").status, 200);
  EXPECT_TRUE(null_call(c, 1s));
  EXPECT_EQ(c.instrument.client().lines_rejected(), rejected);
  ASSERT_EQ(test::http(control, "POST", "/fault/garbage", R"({"mode": "overlong"})").status, 200);
  EXPECT_TRUE(null_call(c, 1s));
  EXPECT_EQ(c.instrument.client().lines_rejected(), rejected + 1);

  // Reboot: lock on BS1 and set a station, then the instrument is busy and forgets both.
  const auto s = load_scene(test::shipped_scene("paper-2023.json"));
  ASSERT_TRUE(c(c.instrument.level()));
  const auto truth = test::http(control, "GET", "/truth").body;
  const auto& st = truth["station"];
  const geo::grid_point station{st["northing"], st["easting"], st["height"]};
  const auto& bs1 = truth["control_points"][0];
  const auto x = test::expect_sight(s, station, st["orientation_rad"],
                                    {bs1["northing"], bs1["easting"], bs1["height"]}, 0.0);
  ASSERT_TRUE(c(c.instrument.point_at(x.hz, x.v)));
  bool locked = false;
  for (int attempt = 0; attempt < 4 && !locked; ++attempt) {
    locked = static_cast<bool>(c(c.instrument.lock_in()));
  }
  ASSERT_TRUE(locked);
  ASSERT_TRUE(c(c.instrument.lock_status()).value());
  auto set = c(c.instrument.client().call(geocom::tmc_set_station_request(1.0, 2.0, 3.0, 0.5), 1s));
  ASSERT_TRUE(set && set->message.rc == 0);

  ASSERT_EQ(test::http(control, "POST", "/fault/reboot", R"({"busy_s": 150})").status, 200);
  const auto busy = c(c.instrument.identify());
  ASSERT_FALSE(busy);
  EXPECT_EQ(busy.error(), geocom::make_rc_error(1293));
  EXPECT_EQ(busy.error().message(), geocom::make_rc_error(1293).message());
  const auto busy_lock = c(c.instrument.lock_status());
  ASSERT_FALSE(busy_lock);
  EXPECT_EQ(busy_lock.error().value(), 1293);
  std::this_thread::sleep_for(1600ms);  // 150 s of scene time at 100x
  const auto after = c(c.instrument.lock_status());
  ASSERT_TRUE(after);
  EXPECT_FALSE(*after);
  auto station_now = c(c.instrument.client().call(geocom::tmc_get_station_request(), 1s));
  ASSERT_TRUE(station_now);
  const auto parsed = geocom::parse_tmc_get_station(station_now->message);
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->e0, 0.0);
  EXPECT_EQ(parsed->instrument_height, 0.0);
  EXPECT_EQ(test::http(control, "GET", "/status").body["levelling"], "idle");

  // Support advance: the instrument, level again, sees a tilt jump; the truth moved 0.8 m.
  const auto levelled = c(c.instrument.level());
  ASSERT_TRUE(levelled);
  const auto moved = test::http(control, "POST", "/station/advance");
  ASSERT_EQ(moved.status, 200);
  EXPECT_NEAR(std::hypot(moved.body["station"]["northing"].get<double>() - station.northing,
                         moved.body["station"]["easting"].get<double>() - station.easting),
              s.station.advance.distance, 1e-9);
  const auto tilted = c(c.instrument.read_level());
  ASSERT_TRUE(tilted);
  EXPECT_FALSE(tilted->level);
  EXPECT_GT(std::hypot(tilted->cross_tilt_rad - levelled->cross_tilt_rad,
                       tilted->length_tilt_rad - levelled->length_tilt_rad),
            geo::arcsec_to_rad(10.0));
  EXPECT_EQ(sim.stop(), 0);
}

// The mover of the unit scene, faster and further along, reaches the leg about 11.7 s after boot.
TEST(SimFaults, OcclusionLosesTheLockWhenTheTruthSaysSo) {
  const auto dir = test::scratch_dir("occlusion");
  auto doc = test::base_scene();
  doc["targets"][2]["path"]["speed_mps"] = 2.0;
  doc["targets"][2]["path"]["start_m"] = 6.0;
  const auto scene_path = dir + "/scene.json";
  std::ofstream(scene_path) << doc.dump(2);
  const auto log_path = dir + "/truth.jsonl";
  test::sim_process sim({"--scene", scene_path, "--listen", "127.0.0.1:0", "--control",
                         "127.0.0.1:0", "--truth-log", log_path},
                        dir + "/stderr.txt");
  ASSERT_NE(sim.geocom_port(), 0) << sim.start_line();
  const auto s = parse_scene(doc);
  // Independently: the sight to (N = 6 + 2 t, E = 30) passes within 0.2 m of (15, 15).
  double hidden = -1.0;
  for (double t = 0.0; t < 15.0; t += 1e-4) {
    const double n = 6.0 + 2.0 * t;
    if (15.0 * std::abs(30.0 - n) / std::hypot(n, 30.0) < 0.2) {
      hidden = t;
      break;
    }
  }
  ASSERT_GT(hidden, 11.0);
  const auto boot = parse_iso8601(
      test::http(sim.control_port(), "GET", "/status").body["boot"].get<std::string>());
  ASSERT_TRUE(boot);

  client c(test::client_config(sim.geocom_port()));
  ASSERT_TRUE(c(c.instrument.connect()));
  ASSERT_TRUE(c(c.instrument.level()));
  const auto when = *boot + std::chrono::seconds(6);
  const auto truth = test::http(sim.control_port(), "GET", "/truth?t=" + format_iso8601(when)).body;
  const auto& st = truth["station"];
  const auto& mover = truth["targets"][2];
  const auto x =
      test::expect_sight(s, {st["northing"], st["easting"], st["height"]}, st["orientation_rad"],
                         {mover["northing"], mover["easting"], mover["height"]}, 1.0);
  ASSERT_TRUE(c(c.instrument.point_at(x.hz, x.v)));
  ASSERT_LT(std::chrono::system_clock::now(), when) << "too slow to set up before the shot";
  std::this_thread::sleep_until(when);
  bool locked = false;
  for (int attempt = 0; attempt < 4 && !locked; ++attempt) {
    if (!c(c.instrument.search({geo::deg_to_rad(3.0), geo::deg_to_rad(3.0)}))) continue;
    locked = static_cast<bool>(c(c.instrument.lock_in()));
  }
  ASSERT_TRUE(locked);
  ASSERT_TRUE(c(c.instrument.start_tracking()));
  std::optional<std::chrono::system_clock::time_point> lost_at;
  while (std::chrono::system_clock::now() < *boot + std::chrono::seconds(14)) {
    const auto m = c(c.instrument.measure());
    ASSERT_TRUE(m);
    if (!m->slope) {
      lost_at = m->received_at;
      break;
    }
  }
  ASSERT_TRUE(lost_at) << "the lock survived the occlusion";
  EXPECT_FALSE(c(c.instrument.lock_status()).value());
  EXPECT_EQ(sim.stop(), 0);

  // The last distance was measured before the leg hid the prism; the loss came soon after.
  const auto log = test::read_json_lines(log_path);
  std::optional<utc_time> last_with_slope;
  for (const auto& line : log) {
    if (line["kind"] == "observation" && !line["served"]["slope"].is_null()) {
      last_with_slope = parse_iso8601(line["t_distance"].get<std::string>());
    }
  }
  ASSERT_TRUE(last_with_slope);
  const auto hidden_at = *boot + std::chrono::duration_cast<std::chrono::microseconds>(
                                     std::chrono::duration<double>(hidden));
  EXPECT_LE(*last_with_slope, hidden_at);
  EXPECT_GT(*last_with_slope, hidden_at - std::chrono::milliseconds(500));
  EXPECT_LT(*lost_at - hidden_at, std::chrono::milliseconds(500));
  test::expect_noise_model(test::judge(s, log));
}

}  // namespace
}  // namespace gyrorts::sim

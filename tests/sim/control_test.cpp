// control_test.cpp: the control routes and the line handling of the simulator (faults, CRC),
// without sockets; the command line.
#include "drivers/geocom/rpc.hpp"
#include "drivers/sim/cli.hpp"
#include "drivers/sim/control_routes.hpp"
#include "drivers/sim/simulator.hpp"
#include "sim_test_support.hpp"

#include <gtest/gtest.h>

#include <variant>

namespace gyrorts::sim {
namespace {

nlohmann::json body_of(const control_answer& a) {
  return nlohmann::json::parse(a.body);
}

TEST(Control, TruthNowAndAtAGivenTime) {
  simulator sim(test::base_scene(), 1, "");
  auto a = route_control(sim, "GET", "/truth", "");
  ASSERT_EQ(a.status, 200);
  const auto now = body_of(a);
  EXPECT_EQ(now["station"]["northing"], 4374000.0);
  const std::string before = format_iso8601(sim.clock().to_utc(sim.now()));
  a = route_control(sim, "POST", "/station/advance", R"({"distance_m": 1.5})");
  ASSERT_EQ(a.status, 200);
  const double moved = body_of(a)["station"]["northing"].get<double>();
  EXPECT_NEAR(moved, 4374000.0 + 1.5 * std::cos(geo::deg_to_rad(120.0)), 1e-9);
  // The past keeps its station; a time with an offset or percent-encoded works too.
  a = route_control(sim, "GET", "/truth?t=" + before, "");
  ASSERT_EQ(a.status, 200);
  EXPECT_EQ(body_of(a)["station"]["northing"], 4374000.0);
  EXPECT_EQ(body_of(a)["t"], before);
  a = route_control(sim, "GET", "/truth?t=2100-01-01T08:00:00%2B08:00", "");
  ASSERT_EQ(a.status, 200);
  EXPECT_EQ(body_of(a)["t"], "2100-01-01T00:00:00.000000Z");
  EXPECT_NEAR(body_of(a)["station"]["northing"].get<double>(), moved, 1e-9);
  a = route_control(sim, "GET", "/truth?t=tomorrow", "");
  EXPECT_EQ(a.status, 400);
  EXPECT_EQ(body_of(a)["key"], "t");
}

TEST(Control, ParamsAreValidatedAndNamed) {
  simulator sim(test::base_scene(), 1, "");
  auto a = route_control(sim, "POST", "/params", R"({"rts": {"angle_sigma_arcsec": 2.0}})");
  ASSERT_EQ(a.status, 200) << a.body;
  EXPECT_NEAR(sim.engine().current_scene().rts.angle_sigma, geo::arcsec_to_rad(2.0), 1e-15);
  EXPECT_EQ(sim.document()["rts"]["angle_sigma_arcsec"], 2.0);
  a = route_control(sim, "POST", "/params", R"({"rts": {"latency_ms": "soon"}})");
  EXPECT_EQ(a.status, 400);
  EXPECT_EQ(body_of(a)["key"], "/rts/latency_ms");
  a = route_control(sim, "POST", "/params", R"({"station": {"northing": 1}})");
  EXPECT_EQ(a.status, 400);
  EXPECT_EQ(body_of(a)["key"], "/station");
  a = route_control(sim, "POST", "/params", "{not json");
  EXPECT_EQ(a.status, 400);
  EXPECT_EQ(body_of(a)["key"], "/");
  // A rejected patch changes nothing.
  EXPECT_NEAR(sim.engine().current_scene().rts.angle_sigma, geo::arcsec_to_rad(2.0), 1e-15);
}

TEST(Control, FaultsAndErrors) {
  simulator sim(test::base_scene(), 1, "");
  EXPECT_EQ(body_of(route_control(sim, "POST", "/fault/drop", ""))["dropped"], false);
  bool dropped = false;
  sim.set_dropper([&] { return dropped = true; });
  EXPECT_EQ(body_of(route_control(sim, "POST", "/fault/drop", "{}"))["dropped"], true);
  EXPECT_TRUE(dropped);
  EXPECT_EQ(route_control(sim, "POST", "/fault/stall", R"({"seconds": 2})").status, 200);
  EXPECT_GT(sim.faults().stall_until, sim.now() + test::at(1.9));
  EXPECT_EQ(route_control(sim, "POST", "/fault/stall", "{}").status, 400);
  EXPECT_EQ(route_control(sim, "POST", "/fault/garbage", R"({"mode": "noise"})").status, 200);
  EXPECT_EQ(route_control(sim, "POST", "/fault/garbage", R"({"mode": "loud"})").status, 400);
  EXPECT_EQ(sim.faults().garbage.size(), 1u);
  // The scene runs 1000 times faster than real time: a day of scene time is 86 s of real time,
  // long enough that the instrument is still busy when the status is read under any load.
  const auto reboot = route_control(sim, "POST", "/fault/reboot", R"({"busy_s": 86400})");
  EXPECT_EQ(reboot.status, 200);
  EXPECT_EQ(route_control(sim, "POST", "/fault/reboot", R"({"busy": 5})").status, 400);
  EXPECT_EQ(route_control(sim, "GET", "/fault/drop", "").status, 405);
  EXPECT_EQ(route_control(sim, "POST", "/truth", "").status, 405);
  EXPECT_EQ(route_control(sim, "GET", "/nowhere", "").status, 404);
  const auto status = body_of(route_control(sim, "GET", "/status", ""));
  EXPECT_EQ(status["busy"], true);
  EXPECT_EQ(status["garbage_queued"], 1);
  EXPECT_EQ(route_control(sim, "GET", "/scene", "").status, 200);
}

TEST(Control, AShiftMovesTheStationAndNothingOnTheInstrumentShowsIt) {
  simulator sim(test::base_scene(), 1, "");
  const auto before = body_of(route_control(sim, "GET", "/truth", ""))["station"];
  const auto status_before = body_of(route_control(sim, "GET", "/status", ""));
  auto a = route_control(sim, "POST", "/fault/shift",
                         R"({"north_m": 0.05, "east_m": -0.03, "height_m": 0.01})");
  ASSERT_EQ(a.status, 200) << a.body;
  const auto after = body_of(route_control(sim, "GET", "/truth", ""))["station"];
  EXPECT_NEAR(after["northing"].get<double>() - before["northing"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(after["easting"].get<double>() - before["easting"].get<double>(), -0.03, 1e-9);
  EXPECT_NEAR(after["height"].get<double>() - before["height"].get<double>(), 0.01, 1e-9);
  EXPECT_EQ(after["orientation_rad"], before["orientation_rad"]);
  const auto status_after = body_of(route_control(sim, "GET", "/status", ""));
  EXPECT_EQ(status_after["incline"], status_before["incline"]);
  EXPECT_EQ(status_after["lock"], status_before["lock"]);
  // Out of range, a stray key, a station the scene does not have: 400 naming it, nothing moved.
  a = route_control(sim, "POST", "/fault/shift", R"({"north_m": 11})");
  EXPECT_EQ(a.status, 400);
  EXPECT_EQ(body_of(a)["key"], "/north_m");
  EXPECT_EQ(route_control(sim, "POST", "/fault/shift", R"({"up_m": 1})").status, 400);
  EXPECT_EQ(route_control(sim, "POST", "/fault/shift", R"({"station": "nope"})").status, 400);
  EXPECT_EQ(route_control(sim, "GET", "/fault/shift", "").status, 405);
  EXPECT_EQ(body_of(route_control(sim, "GET", "/truth", ""))["station"], after);
}

TEST(Control, LinesRepliesAndGarbage) {
  simulator sim(test::base_scene(), 1, "");
  auto out = sim.on_line(std::string("%R1Q,5003:"));
  auto reply = geocom::parse_reply(out.bytes);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->rc, 0);
  EXPECT_EQ(out.bytes.substr(out.bytes.size() - 2), "\r\n");
  // A request with a CRC gets a reply with a CRC; a wrong CRC is a checksum error.
  const auto with_crc = geocom::encode_request({0, 5, {}}, true);
  out = sim.on_line(with_crc.substr(0, with_crc.size() - 2));
  EXPECT_TRUE(has_crc_field(out.bytes));
  EXPECT_TRUE(geocom::parse_reply(out.bytes));
  out = sim.on_line(std::string("%R1Q,0,5,12345:"));
  EXPECT_EQ(geocom::parse_reply(out.bytes)->rc, 3101);
  out = sim.on_line(geocom::result<std::string>(
      boost::system::in_place_error, make_error_code(geocom::client_errc::line_too_long)));
  EXPECT_EQ(geocom::parse_reply(out.bytes)->rc, 3080);

  sim.faults().garbage = {garbage_mode::line, garbage_mode::noise, garbage_mode::overlong};
  out = sim.on_line(std::string("%R1Q,0:"));
  EXPECT_FALSE(geocom::parse_reply(out.bytes));
  geocom::line_framer framer;
  framer.feed(sim.on_line(std::string("%R1Q,0:")).bytes);
  auto line = framer.next();
  ASSERT_TRUE(line && *line);
  EXPECT_TRUE(geocom::parse_reply(**line));  // the noise before it is skipped
  framer.feed(sim.on_line(std::string("%R1Q,0:")).bytes);
  line = framer.next();
  ASSERT_TRUE(line);
  EXPECT_FALSE(*line);  // 70 KiB without a line end
  line = framer.next();
  ASSERT_TRUE(line && *line);
  EXPECT_TRUE(geocom::parse_reply(**line));
  EXPECT_EQ(sim.requests(), 5u);
}

TEST(Cli, ParsesOptions) {
  const auto ok = parse_cli({"--scene", "s.json", "--listen", "127.0.0.1:7201", "--control",
                             "127.0.0.1:0", "--truth-log", "t.jsonl", "--seed", "42"});
  ASSERT_TRUE(std::holds_alternative<cli_options>(ok));
  const auto& o = std::get<cli_options>(ok);
  EXPECT_EQ(o.scene, "s.json");
  EXPECT_EQ(o.listen.port, 7201);
  ASSERT_TRUE(o.control);
  EXPECT_EQ(o.control->port, 0);
  EXPECT_EQ(o.truth_log, "t.jsonl");
  EXPECT_EQ(o.seed, 42u);
  const auto error = [](std::vector<std::string> args) {
    const auto r = parse_cli(args);
    return std::holds_alternative<cli_error>(r) ? std::get<cli_error>(r).message : "";
  };
  EXPECT_NE(error({"--listen", "127.0.0.1:1"}), "");
  EXPECT_NE(error({"--scene", "s"}), "");
  EXPECT_NE(error({"--scene", "s", "--listen", "localhost:1"}), "");
  EXPECT_NE(error({"--scene", "s", "--listen", "127.0.0.1:70000"}), "");
  EXPECT_NE(error({"--scene", "s", "--listen", "127.0.0.1:1", "--control", "10.0.0.1:2"}), "");
  EXPECT_NE(error({"--scene", "s", "--listen", "127.0.0.1:1", "--seed", "-3"}), "");
  EXPECT_NE(error({"--scene", "s", "--listen", "127.0.0.1:1", "--bogus", "1"}), "");
  EXPECT_TRUE(std::get<cli_options>(parse_cli({"--help"})).help);
  EXPECT_TRUE(std::get<cli_options>(parse_cli({"-h"})).help);
  EXPECT_TRUE(std::get<cli_options>(parse_cli({"--version"})).version);
  // The shared parser's wording, and --flag=value.
  EXPECT_EQ(error({"--scene", "s", "--listen", "127.0.0.1:1", "--bogus", "1"}),
            "unknown option '--bogus'");
  EXPECT_EQ(error({"--scene"}), "option '--scene' needs a value (FILE)");
  const auto joined = parse_cli({"--scene=s.json", "--listen=127.0.0.1:7201", "--seed=7"});
  ASSERT_TRUE(std::holds_alternative<cli_options>(joined));
  EXPECT_EQ(std::get<cli_options>(joined).scene, "s.json");
  EXPECT_EQ(std::get<cli_options>(joined).listen.port, 7201);
  EXPECT_EQ(std::get<cli_options>(joined).seed, 7u);
  // --replay instead of --scene, and without the scene's options.
  const auto replay = parse_cli({"--replay", "face.trace", "--listen", "127.0.0.1:0"});
  ASSERT_TRUE(std::holds_alternative<cli_options>(replay));
  EXPECT_EQ(std::get<cli_options>(replay).replay, "face.trace");
  EXPECT_EQ(std::get<cli_options>(replay).scene, "");
  EXPECT_EQ(error({"--replay", "t", "--scene", "s", "--listen", "127.0.0.1:1"}),
            "give --scene or --replay, not both");
  EXPECT_EQ(error({"--replay", "t", "--listen", "127.0.0.1:1", "--control", "127.0.0.1:2"}),
            "option '--control' needs a scene, not --replay");
  EXPECT_EQ(error({"--replay", "t", "--listen", "127.0.0.1:1", "--seed", "3"}),
            "option '--seed' needs a scene, not --replay");
  EXPECT_EQ(error({"--replay", "t"}), "option '--listen' is required");
  EXPECT_EQ(error({"--listen", "127.0.0.1:1"}), "option '--scene' (or '--replay') is required");
  EXPECT_TRUE(parse_host_port("[::1]:80"));
  EXPECT_TRUE(is_loopback("::1"));
  EXPECT_FALSE(is_loopback("192.168.1.1"));
}

}  // namespace
}  // namespace gyrorts::sim

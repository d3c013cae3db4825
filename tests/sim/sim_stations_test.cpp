// sim_stations_test.cpp: gyrorts-sim with the two-station face: a GeoCOM port per station, each
// answering as its own instrument; the shearer measured from each station in the direction the
// truth gives from that station; an advance of one station moves that one only; --listen counts.
#include "drivers/sim/scene.hpp"
#include "sim_integration_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>
#include <set>

namespace gyrorts::sim {
namespace {

using test::client;

const std::string face_scene = test::shipped_scene("face-300m-two-stations.json");

const nlohmann::json* station_in(const nlohmann::json& truth, const std::string& id) {
  for (const auto& st : truth["stations"]) {
    if (st["id"] == id) return &st;
  }
  ADD_FAILURE() << "no station " << id << " in the truth";
  return nullptr;
}

geo::grid_point point_of(const nlohmann::json& j) {
  return {j["northing"], j["easting"], j["height"]};
}

// The truth at a UTC time as the truth log writes it ("...Z").
nlohmann::json truth_at(std::uint16_t control, const std::string& t) {
  return test::http(control, "GET", "/truth?t=" + t).body;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(SimStations, EachPortIsItsOwnInstrumentAndSeesTheShearerFromItsStation) {
  const auto dir = test::scratch_dir("stations");
  const auto log_path = dir + "/truth.jsonl";
  test::sim_process sim({"--scene", face_scene, "--listen", "127.0.0.1:0", "--control",
                         "127.0.0.1:0", "--truth-log", log_path, "--seed", "22"},
                        dir + "/stderr.txt");
  ASSERT_NE(sim.geocom_port(), 0) << sim.start_line();
  ASSERT_EQ(sim.geocom_ports().size(), 2u) << sim.start_line();
  EXPECT_EQ(sim.geocom_port("face-1"), sim.geocom_port());  // the first station's, as before
  ASSERT_NE(sim.geocom_port("face-2"), 0);
  EXPECT_NE(sim.geocom_port("face-2"), sim.geocom_port("face-1"));
  const auto s = load_scene(face_scene);
  const auto control = sim.control_port();

  const std::map<std::string, std::string> serials = {{"face-1", "3004711"}, {"face-2", "3004802"}};
  std::map<std::string, std::vector<drivers::measurement>> measured;
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& id = s.stations[k].station.id;
    const auto view = station_view(s, k);
    client c(test::client_config(sim.geocom_port(id)));
    ASSERT_TRUE(c(c.instrument.connect())) << id;
    const auto who = c(c.instrument.identify());
    ASSERT_TRUE(who) << id;
    EXPECT_EQ(who->serial, serials.at(id));
    EXPECT_EQ(who->name, s.identity.name);
    const auto level = c(c.instrument.level());
    ASSERT_TRUE(level) << id << ": " << level.error().message();
    ASSERT_TRUE(level->level) << id;

    // Point where the truth says the shearer is as seen from this station, then let the ATR take
    // it and lock on (it moves at 0.25 m/s).
    const auto truth = test::http(control, "GET", "/truth").body;
    const auto* st = station_in(truth, id);
    ASSERT_TRUE(st);
    const auto x = test::expect_sight(view, point_of(*st), (*st)["orientation_rad"],
                                      point_of(truth["targets"][0]), s.targets[0].reflector_height);
    ASSERT_TRUE(c(c.instrument.point_at(x.hz, x.v))) << id;
    bool locked = false;
    for (int attempt = 0; attempt < 4 && !locked; ++attempt) {
      const drivers::search_window window{geo::deg_to_rad(1.0), geo::deg_to_rad(1.0)};
      if (!c(c.instrument.search(window))) continue;
      locked = c(c.instrument.lock_in()).has_value();
    }
    ASSERT_TRUE(locked) << id;
    ASSERT_TRUE(c(c.instrument.start_tracking())) << id;
    for (int i = 0; i < 20; ++i) {
      const auto m = c(c.instrument.measure());
      ASSERT_TRUE(m) << id << ": " << m.error().message();
      ASSERT_TRUE(m->slope) << id;
      measured[id].push_back(*m);
    }
  }

  // Each measurement against the truth at its epochs, asked of GET /truth for the station it was
  // measured from: the angles at the angle epoch, the slope at the distance epoch.
  const auto log = test::read_json_lines(log_path);
  const auto& rts = s.rts;
  const double sigma_angle = std::hypot(rts.angle_sigma, rts.angle_resolution / std::sqrt(12.0));
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& id = s.stations[k].station.id;
    const auto view = station_view(s, k);
    std::size_t joined = 0;
    for (const auto& m : measured[id]) {
      const nlohmann::json* line = nullptr;
      for (const auto& l : log) {
        if (l["kind"] == "observation" && l["served"]["slope"].is_number() &&
            l["served"]["hz"].get<double>() == m.hz && l["served"]["v"].get<double>() == m.v &&
            l["served"]["slope"].get<double>() == *m.slope) {
          line = &l;
        }
      }
      ASSERT_TRUE(line) << id << ": a measurement not in the truth log";
      EXPECT_EQ((*line)["station"], id);
      EXPECT_EQ((*line)["prism"], "shearer-1");
      const auto at_angles = truth_at(control, (*line)["t"].get<std::string>());
      const auto at_distance = truth_at(control, (*line)["t_distance"].get<std::string>());
      const auto* st = station_in(at_angles, id);
      ASSERT_TRUE(st);
      EXPECT_EQ(point_of((*line)["station_truth"]).northing, point_of(*st).northing);
      const auto expected =
          test::expect_sight(view, point_of(*st), (*st)["orientation_rad"],
                             point_of(at_angles["targets"][0]), s.targets[0].reflector_height);
      const auto expected_slope =
          test::expect_sight(view, point_of(*st), (*st)["orientation_rad"],
                             point_of(at_distance["targets"][0]), s.targets[0].reflector_height);
      double hz = m.hz, v = m.v;
      if (v > geo::pi) {
        hz = geo::normalize_2pi(hz - geo::pi);
        v = geo::two_pi - v;
      }
      EXPECT_LT(std::abs(geo::angle_difference(hz, expected.hz)), 6.0 * sigma_angle) << id;
      EXPECT_LT(std::abs(v - expected.v), 6.0 * sigma_angle) << id;
      const double sigma_slope = rts.distance_sigma_a +
                                 rts.distance_sigma_ppm * 1e-6 * expected_slope.slope +
                                 rts.distance_resolution;
      EXPECT_LT(std::abs(*m.slope - expected_slope.slope), 6.0 * sigma_slope) << id;
      ++joined;
    }
    EXPECT_EQ(joined, 20u) << id;
  }
  // The two stations saw the shearer from places 270 m apart: their distances differ.
  EXPECT_GT(std::abs(*measured["face-2"].front().slope - *measured["face-1"].front().slope), 100.0);

  // /status lists both instruments, each with its own link.
  const auto status = test::http(control, "GET", "/status").body;
  ASSERT_EQ(status["stations"].size(), 2u);
  EXPECT_EQ(status["stations"][1]["id"], "face-2");
  EXPECT_EQ(status["stations"][1]["serial"], 3004802);
  EXPECT_GT(status["stations"][1]["requests"].get<int>(), 20);
  EXPECT_EQ(sim.stop(SIGTERM), 0);
}

TEST(SimStations, AnAdvanceOfOneStationMovesThatOneOnly) {
  const auto dir = test::scratch_dir("stations-advance");
  test::sim_process sim(
      {"--scene", face_scene, "--listen", "127.0.0.1:0", "--control", "127.0.0.1:0"},
      dir + "/stderr.txt");
  ASSERT_NE(sim.control_port(), 0) << sim.start_line();
  const auto control = sim.control_port();
  const auto before = test::http(control, "GET", "/truth").body;
  ASSERT_EQ(before["stations"].size(), 2u);
  EXPECT_EQ(before["station"], before["stations"][0]);

  // Several stations: an advance names its station.
  auto r = test::http(control, "POST", "/station/advance", "{}");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.body["key"], "/station");
  r = test::http(control, "POST", "/station/advance", R"({"station": "face-2"})");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body["station"]["id"], "face-2");

  const auto after = test::http(control, "GET", "/truth").body;
  const double az = geo::deg_to_rad(120.0);
  const auto p1 = point_of(*station_in(before, "face-1")),
             q1 = point_of(*station_in(after, "face-1"));
  const auto p2 = point_of(*station_in(before, "face-2")),
             q2 = point_of(*station_in(after, "face-2"));
  EXPECT_EQ(q1.northing, p1.northing);
  EXPECT_EQ(q1.easting, p1.easting);
  EXPECT_NEAR(q2.northing - p2.northing, 0.865 * std::cos(az), 1e-9);
  EXPECT_NEAR(q2.easting - p2.easting, 0.865 * std::sin(az), 1e-9);
  EXPECT_EQ(after["stations"][0]["orientation_rad"], before["stations"][0]["orientation_rad"]);
  // The past keeps face-2 where it stood.
  const auto past = truth_at(control, before["t"].get<std::string>());
  EXPECT_EQ(point_of(*station_in(past, "face-2")).northing, p2.northing);

  // A fault names its station too; it hits that link only.
  EXPECT_EQ(test::http(control, "POST", "/fault/stall", R"({"seconds": 2})").status, 400);
  ASSERT_EQ(
      test::http(control, "POST", "/fault/stall", R"({"station": "face-1", "seconds": 2})").status,
      200);
  const auto status = test::http(control, "GET", "/status").body;
  EXPECT_EQ(status["stations"][0]["stalled"], true);
  EXPECT_EQ(status["stations"][1]["stalled"], false);
  EXPECT_EQ(sim.stop(SIGTERM), 0);
}

TEST(SimStations, ListenOncePerStationOrOnceForAll) {
  const auto dir = test::scratch_dir("stations-listen");
  {
    // One --listen per station, in order.
    test::sim_process sim(
        {"--scene", face_scene, "--listen", "127.0.0.1:0", "--listen", "127.0.0.1:0"},
        dir + "/two.txt");
    ASSERT_EQ(sim.geocom_ports().size(), 2u) << sim.start_line();
    EXPECT_NE(sim.geocom_port("face-1"), sim.geocom_port("face-2"));
    test::raw_client second(sim.geocom_port("face-2"));
    EXPECT_EQ(second.call("%R1Q,5003,2:\r\n"), "%R1P,0,2:0,3004802\r\n");
    test::raw_client first(sim.geocom_port("face-1"));
    EXPECT_EQ(first.call("%R1Q,5003,3:\r\n"), "%R1P,0,3:0,3004711\r\n");
    EXPECT_EQ(sim.stop(SIGTERM), 0);
  }
  {
    // Three for two stations: a usage error naming the count.
    test::sim_process sim({"--scene", face_scene, "--listen", "127.0.0.1:0", "--listen",
                           "127.0.0.1:0", "--listen", "127.0.0.1:0"},
                          dir + "/three.txt");
    EXPECT_EQ(sim.wait(), 2);
    const auto err = read_file(dir + "/three.txt");
    EXPECT_NE(err.find("given 3 times for a scene of 2 stations (face-1, face-2)"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("usage: gyrorts-sim"), std::string::npos) << err;
  }
  {
    // Two for the demo's one station.
    test::sim_process sim({"--scene", test::shipped_scene("demo-face.json"), "--listen",
                           "127.0.0.1:0", "--listen", "127.0.0.1:0"},
                          dir + "/demo.txt");
    EXPECT_EQ(sim.wait(), 2);
    EXPECT_NE(read_file(dir + "/demo.txt").find("given 2 times for a scene of 1 station"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace gyrorts::sim

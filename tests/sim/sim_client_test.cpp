// sim_client_test.cpp: the project's GeoCOM client drives gyrorts-sim over TCP through level,
// north seek, search, lock and track; its results are judged against the truth log.
#include "drivers/sim/scene.hpp"
#include "sim_integration_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <thread>

namespace gyrorts::sim {
namespace {

using test::client;

geo::grid_point mark_of(const nlohmann::json& truth, const std::string& id) {
  for (const char* list : {"control_points", "targets"}) {
    for (const auto& p : truth[list]) {
      if (p["id"] == id) return {p["northing"], p["easting"], p["height"]};
    }
  }
  ADD_FAILURE() << "no " << id << " in the truth";
  return {};
}

double reflector_of(const scene& s, const std::string& id) {
  for (const auto* list : {&s.control_points, &s.targets}) {
    for (const auto& p : *list) {
      if (p.id == id) return p.reflector_height;
    }
  }
  return 0.0;
}

// ATR may miss (success probability) or see a false second target: try a few times, as a
// service does.
bool acquire(client& c, bool search_first) {
  for (int attempt = 0; attempt < 4; ++attempt) {
    const drivers::search_window window{geo::deg_to_rad(0.5), geo::deg_to_rad(0.5)};
    if (search_first && !c(c.instrument.search(window))) continue;
    if (c(c.instrument.fine_adjust({0.005, 0.005}))) return true;
  }
  return false;
}

// Per-axis z-scores of coordinates computed with geo's forward reductions (the service's chain)
// from the client's observations, from the true station and orientation, against the truth.
void expect_coordinate_errors(const scene& s, const std::vector<nlohmann::json>& log) {
  const auto& rts = s.rts;
  const double qa = rts.angle_resolution, qs = rts.distance_resolution;
  const double sa = std::sqrt(rts.angle_sigma * rts.angle_sigma + qa * qa / 12.0);
  std::vector<double> radial, across, vertical;
  for (const auto& line : log) {
    if (line["kind"] != "observation" || line["served"]["slope"].is_null()) continue;
    const auto& st = line["station_truth"];
    const geo::grid_point station{st["northing"], st["easting"], st["height"]};
    const auto params = test::reduction_for(s, station);
    const double hz = line["served"]["hz"], v = line["served"]["v"];
    const double slope = line["served"]["slope"];
    const double r = reflector_of(s, line["prism"]);
    const double alpha = hz + st["orientation_rad"].get<double>();
    const double d = geo::grid_distance(geo::horizontal_distance(slope, v), params);
    const double dn =
        station.northing + d * std::cos(alpha) - line["true"]["northing"].get<double>();
    const double de = station.easting + d * std::sin(alpha) - line["true"]["easting"].get<double>();
    const double dh = station.height +
                      geo::height_difference(slope, v, s.station.instrument_height, r, params) -
                      line["true"]["height"].get<double>();
    const double sd0 = rts.distance_sigma_a + rts.distance_sigma_ppm * 1e-6 * slope;
    const double ss = std::sqrt(sd0 * sd0 + qs * qs / 12.0);
    const double k = geo::grid_reduction_factor(params);
    const double sigma_r = k * std::hypot(std::sin(v) * ss, slope * std::cos(v) * sa);
    const double sigma_c = d * sa;
    const double sigma_h = std::hypot(std::cos(v) * ss, slope * std::sin(v) * sa);
    radial.push_back((dn * std::cos(alpha) + de * std::sin(alpha)) / sigma_r);
    across.push_back((-dn * std::sin(alpha) + de * std::cos(alpha)) / sigma_c);
    vertical.push_back(dh / sigma_h);
  }
  ASSERT_GT(radial.size(), 100u);
  const double mean_tol = 4.5 / std::sqrt(static_cast<double>(radial.size()));
  for (const auto* z : {&radial, &across, &vertical}) {
    const auto st = test::stats_of(*z);
    EXPECT_NEAR(st.mean, 0.0, mean_tol);
    EXPECT_NEAR(st.sd, 1.0, 4.5 / std::sqrt(2.0 * static_cast<double>(radial.size() - 1)));
  }
}

TEST(SimClient, PaperExperimentThroughTheProjectsClient) {
  const auto dir = test::scratch_dir("paper");
  const auto log_path = dir + "/truth.jsonl";
  test::sim_process sim(
      {"--scene", test::shipped_scene("paper-2023.json"), "--listen", "127.0.0.1:0", "--control",
       "127.0.0.1:0", "--truth-log", log_path, "--seed", "2023"},
      dir + "/stderr.txt");
  ASSERT_NE(sim.geocom_port(), 0) << sim.start_line();
  // Faster than the paper's 3 Hz so that the test takes seconds; the noise model is unchanged.
  ASSERT_EQ(test::http(sim.control_port(), "POST", "/params",
                       R"({"rts": {"max_rate_hz": 100, "latency_ms": 2}})")
                .status,
            200);
  const auto s = load_scene(test::shipped_scene("paper-2023.json"));

  client c(test::client_config(sim.geocom_port()));
  ASSERT_TRUE(c(c.instrument.connect()));
  const auto id = c(c.instrument.identify());
  ASSERT_TRUE(id);
  EXPECT_EQ(id->name, s.identity.name);
  const auto level = c(c.instrument.level());
  ASSERT_TRUE(level) << level.error().message();
  EXPECT_TRUE(level->level);
  EXPECT_LT(std::hypot(level->cross_tilt_rad, level->length_tilt_rad),
            level->compensator_range_rad);
  const auto seek = c(c.instrument.north_seek());
  ASSERT_TRUE(seek) << seek.error().message();
  EXPECT_EQ(seek->duration, std::chrono::milliseconds(300000));

  // The service's orientation from the gyro (Eq. 2) with the certificate's constant: off by the
  // difference between the gyro's true constant and the certificate's.
  const auto truth = test::http(sim.control_port(), "GET", "/truth").body;
  const geo::grid_point station{truth["station"]["northing"], truth["station"]["easting"],
                                truth["station"]["height"]};
  const double omega_true = truth["station"]["orientation_rad"];
  const double omega = geo::orientation_from_gyro(
      seek->hz, seek->gyro_azimuth, s.gyro.nominal_constant, test::convergence_for(s, station));
  EXPECT_NEAR(geo::rad_to_arcsec(geo::angle_difference(omega, omega_true)),
              -geo::rad_to_arcsec(s.gyro.true_constant - s.gyro.nominal_constant),
              4.0 * geo::rad_to_arcsec(s.gyro.run_sigma));

  std::vector<drivers::measurement> got;
  for (const std::string target : {"BS1", "BS2", "508-1", "508-2", "508-3", "508-4"}) {
    const auto x =
        test::expect_sight(s, station, omega, mark_of(truth, target), reflector_of(s, target));
    ASSERT_TRUE(c(c.instrument.point_at(x.hz, x.v))) << target;
    if (target == "508-1") {
      // 508-3 lies half a degree beside it, 33 m further: PowerSearch's range tells them apart.
      const drivers::search_window window{geo::deg_to_rad(1.0), geo::deg_to_rad(1.0)};
      ASSERT_TRUE(c(c.instrument.power_search(window, 45.0, 70.0)));
    }
    ASSERT_TRUE(acquire(c, false)) << target;
    for (int k = 0; k < 120; ++k) {
      const auto m = c(c.instrument.measure());
      ASSERT_TRUE(m) << target << " " << m.error().message();
      ASSERT_TRUE(m->slope) << target;
      got.push_back(*m);
    }
  }
  EXPECT_EQ(sim.stop(SIGTERM), 0);

  const auto log = test::read_json_lines(log_path);
  test::expect_noise_model(test::judge(s, log));
  expect_coordinate_errors(s, log);

  // The truth log holds exactly what the client received, with the epochs the client mapped.
  std::vector<const nlohmann::json*> served;
  for (const auto& line : log) {
    if (line["kind"] == "observation" && line["rpc"] == 2167) served.push_back(&line);
  }
  ASSERT_EQ(served.size(), got.size());
  std::vector<double> epoch_offsets;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ((*served[i])["served"]["hz"].get<double>(), got[i].hz);
    EXPECT_EQ((*served[i])["served"]["v"].get<double>(), got[i].v);
    EXPECT_EQ((*served[i])["served"]["slope"].get<double>(), *got[i].slope);
    const auto t = parse_iso8601((*served[i])["t_distance"].get<std::string>());
    ASSERT_TRUE(t);
    epoch_offsets.push_back(
        std::abs(std::chrono::duration<double>(got[i].measured_at - *t).count()));
  }
  std::sort(epoch_offsets.begin(), epoch_offsets.end());
  EXPECT_LT(epoch_offsets[epoch_offsets.size() / 2], 0.02);  // the median

  // Every sight measured the prism it was meant for.
  std::map<std::string, int> per_prism;
  for (const auto* line : served) ++per_prism[(*line)["prism"].get<std::string>()];
  for (const std::string target : {"BS1", "BS2", "508-1", "508-2", "508-3", "508-4"}) {
    EXPECT_EQ(per_prism[target], 120) << target;
  }

  std::size_t seeks = 0;
  for (const auto& line : log) {
    if (line["kind"] == "north_seek") {
      ++seeks;
      EXPECT_EQ(line["hz"].get<double>(), seek->hz);
      EXPECT_EQ(line["gyro_azimuth"].get<double>(), seek->gyro_azimuth);
    }
  }
  EXPECT_EQ(seeks, 1u);
}

TEST(SimClient, DemoShearerLockedAndTracked) {
  const auto dir = test::scratch_dir("demo");
  const auto log_path = dir + "/truth.jsonl";
  test::sim_process sim(
      {"--scene", test::shipped_scene("demo-face.json"), "--listen", "127.0.0.1:0", "--control",
       "127.0.0.1:0", "--truth-log", log_path, "--seed", "31"},
      dir + "/stderr.txt");
  ASSERT_NE(sim.geocom_port(), 0) << sim.start_line();
  // 50 Hz instead of the scene's 10 Hz: more samples in the same time, the same noise.
  ASSERT_EQ(
      test::http(sim.control_port(), "POST", "/params", R"({"rts": {"max_rate_hz": 50}})").status,
      200);
  const auto s = load_scene(test::shipped_scene("demo-face.json"));
  client c(test::client_config(sim.geocom_port()));
  ASSERT_TRUE(c(c.instrument.connect()));
  ASSERT_TRUE(c(c.instrument.level()));
  const auto seek = c(c.instrument.north_seek());
  ASSERT_TRUE(seek);
  const auto now = test::http(sim.control_port(), "GET", "/truth").body;
  const geo::grid_point station{now["station"]["northing"], now["station"]["easting"],
                                now["station"]["height"]};
  const double omega = geo::orientation_from_gyro(
      seek->hz, seek->gyro_azimuth, s.gyro.nominal_constant, test::convergence_for(s, station));
  // Point where the shearer will be once the telescope has turned, then search and lock.
  const auto later = parse_iso8601(now["t"].get<std::string>()).value() + std::chrono::seconds(2);
  const auto ahead =
      test::http(sim.control_port(), "GET", "/truth?t=" + format_iso8601(later)).body;
  const auto x = test::expect_sight(s, station, omega, mark_of(ahead, "shearer-1"), 1.2);
  ASSERT_TRUE(c(c.instrument.point_at(x.hz, x.v)));
  bool locked = false;
  for (int attempt = 0; attempt < 4 && !locked; ++attempt) {
    const drivers::search_window window{geo::deg_to_rad(1.0), geo::deg_to_rad(1.0)};
    const auto found = c(c.instrument.search(window));
    if (!found) {
      std::cerr << "search: " << found.error().message() << "\n";
      continue;
    }
    const auto lock = c(c.instrument.lock_in());
    if (!lock) std::cerr << "lock: " << lock.error().message() << "\n";
    locked = static_cast<bool>(lock);
  }
  ASSERT_TRUE(locked);
  ASSERT_TRUE(c(c.instrument.lock_status()).value());
  ASSERT_TRUE(c(c.instrument.set_edm_mode(drivers::edm_mode::tracking_continuous)));
  ASSERT_TRUE(c(c.instrument.start_tracking()));
  for (int k = 0; k < 300; ++k) {
    const auto m = c(c.instrument.measure());
    ASSERT_TRUE(m) << m.error().message();
    ASSERT_FALSE(m->warning) << k;
    ASSERT_TRUE(m->slope);
  }
  EXPECT_TRUE(c(c.instrument.lock_status()).value());

  // Now the lock may follow at most 0.0001 deg/s: the shearer is too fast for it. The EDM still
  // hits the prism until it drifts out of the beam, then only angles come back.
  const auto too_fast = std::chrono::system_clock::now();
  ASSERT_EQ(test::http(sim.control_port(), "POST", "/params",
                       R"({"atr": {"max_angular_speed_deg_s": 0.0001}})")
                .status,
            200);
  std::optional<drivers::measurement> lost;
  while (!lost && std::chrono::system_clock::now() < too_fast + std::chrono::seconds(20)) {
    const auto m = c(c.instrument.measure());
    ASSERT_TRUE(m);
    if (!m->slope) lost = *m;
  }
  ASSERT_TRUE(lost);
  EXPECT_TRUE(lost->warning);  // angles only (GRC_TMC_ANGLE_OK): no prism in the beam
  EXPECT_FALSE(c(c.instrument.lock_status()).value());
  EXPECT_EQ(sim.stop(SIGINT), 0);

  // While locked, the observations are the shearer's at their epochs, with the scene's noise.
  auto log = test::read_json_lines(log_path);
  std::erase_if(log, [&](const nlohmann::json& line) {
    return parse_iso8601(line["t"].get<std::string>()).value() > too_fast;
  });
  test::expect_noise_model(test::judge(s, log));
  std::size_t skewed = 0;
  for (const auto& line : log) {
    if (line["kind"] != "observation" || line["rpc"] != 2167 || line["t_distance"].is_null()) {
      continue;
    }
    const auto ta = parse_iso8601(line["t"].get<std::string>()).value();
    const auto td = parse_iso8601(line["t_distance"].get<std::string>()).value();
    EXPECT_EQ(ta - td, std::chrono::milliseconds(15));  // the scene's tracking skew
    ++skewed;
  }
  EXPECT_GE(skewed, 300u);
}

}  // namespace
}  // namespace gyrorts::sim

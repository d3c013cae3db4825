// resetup_test.cpp: the gap from a support advance to the next fix, with and without a north seek.
#include "tests/e2e/e2e_harness.hpp"

#include <cstdio>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

// The stored set-ups of `station` (GET /setups), oldest first.
json setups_of(std::uint16_t port, const std::string& station) {
  return http_get(port, "/api/v1/setups?station=" + station, viewer_token)
      .doc()
      .value("setups", json::array());
}

// The first fix of `station` in `messages` whose set-up is not `old_setup`, or null.
json first_fix_after(const std::vector<json>& messages, const std::string& station,
                     std::int64_t old_setup) {
  for (const auto& f : fixes_of(messages, station))
    if (f.value("setup", std::int64_t{0}) != old_setup) return f;
  return json();
}

// Two stations on the 300 m face, both with a gyro and two control points: face-1 with the
// default resetup block (north seek when needed), face-2 with `north_seek: "always"`. Both set up
// first (north seek and levelling shortened, time_scale 1000), then the scene runs at time_scale
// 1 (the north seek takes its full gyro.duration_s), both supports advance at once and each
// station is told `moved`, as a support controller would. The advance leaves each instrument
// within its compensator's range (tilt sigma 10" per axis against a range of 240"), so neither
// runs its levelling device: the gaps are the set-up proper and the search for the shearer.
TEST(E2EResetup, AfterAnAdvanceFreeStationTakesSecondsAndANorthSeekMinutes) {
  site_options o;
  o.rate_hz = 10;
  o.scene = {{"time_scale", 1000.0}};
  auto scene_stations = face_scene()["stations"];
  for (auto& st : scene_stations) st["advance"]["tilt_sigma_arcsec"] = 10.0;
  o.scene["stations"] = scene_stations;
  face_site site(o);
  ASSERT_EQ(site.stations.size(), 2u);
  // face-2 always runs its gyro: the configuration is given before either station set up.
  ASSERT_EQ(site.serve->stop(), 0);
  site.config["stations"][1]["resetup"] = {{"north_seek", "always"}};
  site.start();
  for (std::size_t k = 0; k < 2; ++k)
    ASSERT_TRUE(site.flowing(k, 20, seconds(240))) << site.scene_stations[k] << " never tracked";

  const double gyro_s = site.scene["gyro"]["duration_s"].get<double>();
  ASSERT_EQ(site.sim.control("/params", {{"time_scale", 1.0}}), 200);

  std::array<std::int64_t, 2> old_setup{}, advanced_us{};
  for (std::size_t k = 0; k < 2; ++k) {
    old_setup[k] = site.fixes(k).back()["setup"].get<std::int64_t>();
    const auto answer = http_post(site.sim.control_port, "/station/advance",
                                  json{{"station", site.scene_stations[k]}}.dump());
    ASSERT_EQ(answer.status, 200) << answer.body;
    advanced_us[k] = iso_to_us(answer.doc()["t"].get<std::string>());
  }
  // `moved` is taken in every state that waits or tracks; while the station searches the prism
  // the advance took from it, it is refused (409) and given again.
  for (std::size_t k = 0; k < 2; ++k) {
    const auto cmd = "/api/v1/stations/" + site.stations[k] + "/commands";
    EXPECT_TRUE(eventually(
        [&] {
          return http_call(site.serve->port, "POST", cmd, operator_token,
                           json{{"command", "moved"}}.dump())
                     .status == 200;
        },
        seconds(30), std::chrono::milliseconds(100)))
        << site.stations[k] << ": moved was never taken";
  }

  // The next fix of a new set-up, each; the north seek's station needs the whole gyro run.
  std::array<json, 2> next;
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(site.streams[k]->wait_for(
        [&](const auto& messages) {
          next[k] = first_fix_after(messages, site.stations[k], old_setup[k]);
          return next[k].is_object();
        },
        seconds(k == 0 ? 120 : 480)))
        << site.stations[k] << ": no fix of a new set-up after the advance";
  }
  ASSERT_FALSE(::testing::Test::HasFailure());

  const char* path[2] = {"free station, no north seek", "north seek (resetup.north_seek always)"};
  std::array<double, 2> gap{};
  for (std::size_t k = 0; k < 2; ++k) {
    gap[k] =
        1e-6 * static_cast<double>(iso_to_us(next[k]["t"].get<std::string>()) - advanced_us[k]);
    std::printf("re-set-up gap %s (%s): %.1f s from the advance to the next fix\n",
                site.scene_stations[k].c_str(), path[k], gap[k]);
    // What the gap consists of: the station's states after the advance, each with its start.
    for (const auto& m : site.streams[k]->messages()) {
      if (m.value("type", "") != "state" || !m.contains("t")) continue;
      const double at =
          1e-6 * static_cast<double>(iso_to_us(m["t"].get<std::string>()) - advanced_us[k]);
      if (at < 0.0 || at > gap[k]) continue;
      std::printf("  +%6.1f s %-26s %s\n", at, m.value("state", "").c_str(),
                  m.value("reason", "").c_str());
    }
  }
  EXPECT_LT(gap[0], 60.0) << "the free station's re-set-up";
  EXPECT_GE(gap[1], gyro_s) << "the north seek's re-set-up";

  // Each new set-up says how it oriented, and stands where the simulator put the station.
  const auto truth = site.sim.truth();
  for (std::size_t k = 0; k < 2; ++k) {
    const auto list = setups_of(site.serve->port, site.stations[k]);
    ASSERT_FALSE(list.empty());
    const auto& s = list.back();
    EXPECT_EQ(s["id"].get<std::int64_t>(), next[k]["setup"].get<std::int64_t>());
    EXPECT_EQ(s["method"], k == 0 ? "free_station" : "free_station_gyro") << site.stations[k];
    const auto& st = truth["stations"][k];
    EXPECT_NEAR(s["northing"].get<double>(), st["northing"].get<double>(), 0.01);
    EXPECT_NEAR(s["easting"].get<double>(), st["easting"].get<double>(), 0.01);
  }
  EXPECT_EQ(site.serve->stop(), 0);
}

}  // namespace
}  // namespace gyrorts::e2e

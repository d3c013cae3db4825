// availability_test.cpp: the two-station face while the shearer passes a leg that hides it from
// face-1: `gyrorts report --availability` finds the occlusion in face-1's gaps, face-2's long
// sight in its own, and the fused track available at least as long as either station, and 98 %
// of the window.
#include "tests/e2e/e2e_harness.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

// u (m along the shearer's path from its first point) of a grid position, on the scene's
// straight-enough path: the chord from the first point to the last.
double along_path(const json& scene, double northing, double easting) {
  const auto& pts = scene["targets"][0]["path"]["points"];
  const double n0 = pts.front()["northing"], e0 = pts.front()["easting"];
  const double dn = pts.back()["northing"].get<double>() - n0;
  const double de = pts.back()["easting"].get<double>() - e0;
  const double len = std::hypot(dn, de);
  return ((northing - n0) * dn + (easting - e0) * de) / len;
}

TEST(E2EAvailability, FusedCoversTheOcclusionOfOneStation) {
  site_options o;
  // The stretches of the shearer's path (u, m along it) hidden from face-1 by leg-27m and leg-71m:
  // the scene's table in docs/simulator.md, computed from the lines of sight by
  // tests/sim/stations_test.cpp. The shearer starts at u = 48 m: on a quiet machine both stations
  // track before it reaches the first (some 40 s later); on a loaded one the test takes the second.
  const std::vector<std::pair<double, double>> shadows = {{58.1, 66.6}, {121.2, 131.3}};
  constexpr double speed_mps = 0.25;
  auto scene = face_scene(o.rate_hz);
  scene["targets"][0]["path"]["start_m"] = 48.0;
  // Two thin posts 5 m from face-1 on its lines of sight to the headgate's control points: face-1's
  // target search, which refuses CP-H1 found in its window without looking past it, then finds
  // the shearer (bearing 32-38 deg from face-1 over this test, the posts 29.5 and 24.8 deg).
  auto occlusions = scene["occlusions"];
  occlusions.push_back({{"id", "post-cp-h1"},
                        {"northing", 4374020.8241},
                        {"easting", 482807.9313},
                        {"radius_m", 0.05}});
  occlusions.push_back({{"id", "post-cp-h2"},
                        {"northing", 4374021.0115},
                        {"easting", 482807.5659},
                        {"radius_m", 0.05}});
  o.scene = {{"time_scale", 1000.0}, {"targets", scene["targets"]}, {"occlusions", occlusions}};
  face_site site(o);
  ASSERT_EQ(site.stations.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
    ASSERT_TRUE(site.flowing(k, 20, seconds(120))) << site.scene_stations[k] << " never tracked";

  const auto shearer_u = [&] {
    const auto truth = site.sim.truth();
    for (const auto& t : truth["targets"])
      return along_path(site.scene, t["northing"], t["easting"]);
    return 0.0;
  };
  const auto state_of = [&](std::size_t k) {
    const auto r = http_get(site.serve->port, "/api/v1/stations/" + site.stations[k], viewer_token);
    return r.status == 200 ? r.doc()["state"].get<std::string>() : std::string();
  };
  const auto travel = [&](double metres) {
    return seconds(static_cast<int>(std::max(metres, 0.0) / speed_mps) + 60);
  };
  // The first shadow still ahead of the shearer with room for a window before it.
  const double u0 = shearer_u();
  const auto shadow = std::find_if(shadows.begin(), shadows.end(),
                                   [&](const auto& s) { return s.first > u0 + 1.0; });
  ASSERT_NE(shadow, shadows.end()) << "the shearer, at u " << u0 << " m once both stations "
                                   << "tracked, is past the legs that hide it from face-1";
  // The window: from 4 m before the shadow, both stations tracking, until the shearer is 5.5 m
  // past it and face-1 tracks it again.
  ASSERT_TRUE(eventually([&] { return shearer_u() > shadow->first - 4.0; },
                         travel(shadow->first - 4.0 - u0), seconds(1)));
  std::int64_t from_us = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_TRUE(site.flowing(k, 2, seconds(10))) << site.scene_stations[k] << " stopped tracking";
    from_us = std::max(from_us, iso_to_us(site.fixes(k).back()["t"]));
  }
  ASSERT_TRUE(eventually([&] { return shearer_u() > shadow->second + 5.5; },
                         travel(shadow->second + 5.5 - u0), seconds(1)));
  ASSERT_TRUE(eventually([&] { return state_of(0) == "tracking"; }, seconds(60), seconds(1)))
      << site.stations[0] << " did not track again after the leg";
  const auto again = site.fixes(0).size();
  ASSERT_TRUE(site.flowing(0, 40, seconds(30)));
  ASSERT_GT(site.fixes(0).size(), again);
  std::int64_t to_us = iso_to_us(site.fixes(0).back()["t"]);
  for (std::size_t k = 1; k < 2; ++k) to_us = std::min(to_us, iso_to_us(site.fixes(k).back()["t"]));
  ASSERT_EQ(site.serve->stop(), 0);

  const auto iso = [](std::int64_t us) {
    const std::time_t s = us / 1000000;
    std::tm tm{};
    gmtime_r(&s, &tm);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06lldZ", tm.tm_year + 1900,
                  tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                  static_cast<long long>(us % 1000000));
    return std::string(buf);
  };
  const auto out = site.dir / "availability.json";
  test::child_process report(
      {{GYRORTS_E2E_SERVE_BIN, "report", "--db", site.options.url, "--availability", "--target",
        site.target, "--from", iso(from_us), "--to", iso(to_us)},
       {},
       test::output::file(out),
       test::output::inherit()});
  const auto status = report.wait(seconds(60));
  ASSERT_TRUE(status && *status == 0) << "gyrorts report --availability failed";
  const auto doc = json::parse(test::read_file(out));
  SCOPED_TRACE(doc.dump(2));
  EXPECT_GT(doc["window_s"].get<double>(), 40.0);
  ASSERT_EQ(doc["stations"].size(), 2u);
  ASSERT_TRUE(doc["fused"].is_object());
  std::map<std::string, json> by_station;
  for (const auto& s : doc["stations"]) by_station[s["source"].get<std::string>()] = s;
  ASSERT_TRUE(by_station.count(site.stations[0]) && by_station.count(site.stations[1]));
  const auto& hidden = by_station[site.stations[0]];
  const auto& other = by_station[site.stations[1]];
  const double fused = doc["fused"]["fraction"].get<double>();
  std::printf("window %.1f s (u %.1f-%.1f m shadow): fused %.4f, %s %.4f, %s %.4f\n",
              doc["window_s"].get<double>(), shadow->first, shadow->second, fused,
              site.scene_stations[0].c_str(), hidden["fraction"].get<double>(),
              site.scene_stations[1].c_str(), other["fraction"].get<double>());

  // face-1 lost the shearer behind the leg for 34-40 s: its longest gap, an occlusion.
  ASSERT_TRUE(hidden["longest_gap"].is_object());
  EXPECT_GT(hidden["longest_gap"]["duration_s"].get<double>(), 20.0);
  EXPECT_EQ(hidden["longest_gap"]["cause"], "occlusion");
  EXPECT_GT(hidden["by_cause"]["occlusion"]["seconds"].get<double>(), 20.0);
  EXPECT_EQ(hidden["by_cause"]["resetup"]["seconds"].get<double>(), 0.0);
  EXPECT_EQ(hidden["by_cause"]["link"]["seconds"].get<double>(), 0.0);
  EXPECT_LT(hidden["fraction"].get<double>(), 0.9);
  // The fused track: at least as available as either station alone, no gap of it an occlusion
  // (face-2 covers face-1's leg), and 98 % of the window. While face-1 is hidden the fused track
  // rests on face-2 alone, whose fixes some 220 m away put the fused sigma_h close to 1 cm, so a
  // few of its updates there may miss it: 100 % and 99.3 % in two runs (the second on a loaded
  // machine, a 0.56 s gap of 13 coarse updates).
  EXPECT_GE(fused, hidden["fraction"].get<double>());
  EXPECT_GE(fused, other["fraction"].get<double>());
  EXPECT_EQ(doc["fused"]["by_cause"]["occlusion"]["seconds"].get<double>(), 0.0);
  EXPECT_GE(fused, 0.98);
  // face-2 saw the shearer all the while, some 200-240 m away: its own fixes' sigma_h (about
  // 15 mm across the line of sight, the free station's orientation from control points 19 and
  // 34 m off) is above 1 cm, so its gaps are precision, none an occlusion.
  EXPECT_EQ(other["by_cause"]["occlusion"]["seconds"].get<double>(), 0.0);
  EXPECT_GE(other["by_cause"]["precision"]["seconds"].get<double>(),
            0.9 * other["gap_s"].get<double>());
}

}  // namespace
}  // namespace gyrorts::e2e

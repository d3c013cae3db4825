// advance_test.cpp: the demo face advancing 20 supports in a row: after each the station sets up
// again, finds the shearer in its moved corridor and tracks it within 1 cm of the truth, and the
// advance it measures is the scene's within 3 sigma; a second run restarts `gyrorts serve` after
// the tenth advance and goes on from the stored set-up and corridor.
#include "tests/e2e/e2e_harness.hpp"

#include <numbers>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

constexpr double pi = std::numbers::pi;

// The stored set-ups of `station` (GET /setups), oldest first.
json setups_of(single_site& site) {
  auto doc =
      http_get(site.serve->port, "/api/v1/setups?station=" + site.station, viewer_token).doc();
  return doc.value("setups", json::array());
}

// The scene's advance split across and along the face line of the config's corridor, computed
// here from the scene and the config alone.
struct expected_advance {
  double advance = 0.0, creep = 0.0, d_northing = 0.0, d_easting = 0.0;
};
expected_advance scene_advance(const json& scene, const json& config) {
  const auto& a = scene["station"]["advance"];
  const double distance = a["distance_m"].get<double>();
  const double azimuth = a["azimuth_deg"].get<double>() * pi / 180.0;
  const auto& r = config["targets"][0]["region"];
  const double face = std::atan2(r["to_easting"].get<double>() - r["from_easting"].get<double>(),
                                 r["to_northing"].get<double>() - r["from_northing"].get<double>());
  expected_advance e;
  e.d_northing = distance * std::cos(azimuth);
  e.d_easting = distance * std::sin(azimuth);
  e.creep = e.d_northing * std::cos(face) + e.d_easting * std::sin(face);
  e.advance = -e.d_northing * std::sin(face) + e.d_easting * std::cos(face);
  return e;
}

// Waits for a set-up newer than `known` set-ups, then for fixes of it; returns the set-up.
json next_setup_tracked(single_site& site, std::size_t known, std::size_t fixes) {
  json setup;
  const bool set_up = eventually(
      [&] {
        const auto list = setups_of(site);
        if (list.size() <= known) return false;
        setup = list.back();
        return true;
      },
      seconds(120), std::chrono::milliseconds(250));
  if (!set_up) return json();
  const auto id = setup["id"].get<std::int64_t>();
  const bool tracked = site.ws->wait_for(
      [&](const auto& messages) {
        std::size_t n = 0;
        for (const auto& f : fixes_of(messages, site.station))
          if (f.value("setup", std::int64_t{0}) == id) ++n;
        return n >= fixes;
      },
      seconds(120));
  return tracked ? setup : json();
}

// The median distance of the stored fixes of set-up `id` from the truth (joined through the
// served slope, tests/e2e/e2e_harness.hpp).
std::pair<double, std::size_t> setup_error(single_site& site, std::int64_t id) {
  auto rows = db_fixes(site.options.url, site.station);
  std::erase_if(rows, [&](const db_fix& f) { return f.setup_id != id; });
  return median_error(site.sim.truth_log, rows, 0);
}

void run_advances(bool restart) {
  site_options o;
  o.static_target = true;  // the shearer stands in sight; it and its path advance with the face
  // The gyro run (300 s of scene time) and the levelling in well under a second each: the test
  // is about the face, not the waits. The scene's advance and noise are the demo's.
  o.scene = {{"time_scale", 1000.0}};
  // A set-up on the demo's one control point takes its orientation from one north seek, so each
  // set-up moves every fix of it by about L * sigma_gyro (L: the control point to the shearer,
  // about 60 m here). With the demo's 15" gyro that is 4.5 mm (sigma), and 1 cm is a 2.2 sigma
  // bound that about one set-up in 40 misses. The 1 cm asked of every one of 20 set-ups holds at
  // 3 sigma with a 5" gyro (a precise mine gyro), which this scene has; the rest is the demo's.
  auto gyro = demo_scene(o.rate_hz, o.static_target)["gyro"];
  gyro["run_sigma_arcsec"] = 5.0;
  gyro["reported_sigma_arcsec"] = 5.0;
  o.scene["gyro"] = gyro;
  single_site site(o);
  const auto scene = scene_of(o);
  const auto expected = scene_advance(scene, site.config);
  ASSERT_TRUE(site.flowing(20, seconds(150))) << "never started tracking";
  auto before = setups_of(site);
  ASSERT_FALSE(before.empty());
  const auto first = before.back();
  const auto truth0 = site.sim.truth();
  double worst_error = 0.0, worst_ratio = 0.0;
  json anchor_setup = first;  // where the corridor in force was given
  for (int k = 1; k <= 20; ++k) {
    const auto known = setups_of(site).size();
    ASSERT_EQ(site.sim.control("/station/advance"), 200) << "advance " << k;
    const auto setup = next_setup_tracked(site, known, 10);
    ASSERT_TRUE(setup.is_object()) << "advance " << k << ": no set-up tracked after it";
    const auto truth = site.sim.truth();
    EXPECT_NEAR(setup["northing"].get<double>(), truth["station"]["northing"].get<double>(), 0.01);
    EXPECT_NEAR(setup["easting"].get<double>(), truth["station"]["easting"].get<double>(), 0.01);
    const auto& a = setup["face"]["advance"];
    ASSERT_TRUE(a.is_object()) << "advance " << k << ": no advance with the set-up";
    EXPECT_TRUE(a["moved"].get<bool>()) << "advance " << k;
    const double sa = a["sigma_advance"].get<double>(), sc = a["sigma_creep"].get<double>();
    EXPECT_GT(sa, 0.0);
    EXPECT_NEAR(a["advance"].get<double>(), expected.advance, 3 * sa) << "advance " << k;
    EXPECT_NEAR(a["creep"].get<double>(), expected.creep, 3 * sc) << "advance " << k;
    worst_ratio =
        std::max(worst_ratio, std::abs(a["advance"].get<double>() - expected.advance) / sa);
    const auto id = setup["id"].get<std::int64_t>();
    ASSERT_TRUE(stored_up_to(site.options.url, site.station,
                             site.fixes().back()["seq"].get<std::int64_t>(), seconds(20)));
    const auto [error, n] = setup_error(site, id);
    EXPECT_GT(n, 5u) << "advance " << k;
    EXPECT_LT(error, 0.01) << "advance " << k << ": median error " << error << " m";
    worst_error = std::max(worst_error, error);
    std::printf(
        "advance %d: set-up %lld, advance %.4f m (sigma %.4f), creep %.4f m, error %.4f m\n", k,
        static_cast<long long>(id), a["advance"].get<double>(), sa, a["creep"].get<double>(),
        error);

    if (restart && k == 10) {
      // An operator PUTs the corridors as GET /targets shows them (where the face is now): they
      // are anchored at this set-up and stored with it at once.
      auto listed = http_get(site.serve->port, "/api/v1/targets", viewer_token).doc();
      json put = json::array();
      for (auto t : listed["targets"]) {
        t.erase("corridor");
        put.push_back(std::move(t));
      }
      const auto given = put[0]["region"];
      const auto answer =
          http_call(site.serve->port, "PUT", "/api/v1/targets", operator_token, put.dump());
      ASSERT_EQ(answer.status, 200) << answer.body;
      anchor_setup = setup;
      // The stale configuration (its approximate position and corridor 8.65 m behind the face)
      // is all the restarted service has, besides what it stored.
      const auto stored = setups_of(site).size();
      ASSERT_EQ(site.serve->stop(), 0);
      site.start();
      const auto again = next_setup_tracked(site, stored, 10);
      ASSERT_TRUE(again.is_object()) << "no set-up tracked after the restart";
      // The PUT's corridor, taken back from the stored set-up, not the configuration's.
      auto after = http_get(site.serve->port, "/api/v1/targets", viewer_token).doc();
      const auto& c = after["targets"][0]["corridor"];
      EXPECT_TRUE(c["anchored"].get<bool>());
      EXPECT_EQ(c["reference"], given);
      EXPECT_NEAR(c["anchor"]["northing"].get<double>(), setup["northing"].get<double>(), 1e-6);
      const auto& b = again["face"]["advance"];
      ASSERT_TRUE(b.is_object());
      EXPECT_FALSE(b["moved"].get<bool>());
      EXPECT_NEAR(b["advance"].get<double>(), 0.0, 3 * b["sigma_advance"].get<double>());
      const auto [e2, n2] = setup_error(site, again["id"].get<std::int64_t>());
      EXPECT_LT(e2, 0.01) << "after the restart: median error " << e2 << " m";
      EXPECT_GT(n2, 5u);
    }
  }
  std::printf("worst median error %.4f m, worst |advance - scene| %.2f sigma\n", worst_error,
              worst_ratio);

  // The corridor GET /targets shows is the configured one moved by the 20 advances.
  auto targets = http_get(site.serve->port, "/api/v1/targets", viewer_token).doc();
  const auto& t = targets["targets"][0];
  const auto& configured = site.config["targets"][0]["region"];
  const auto truth = site.sim.truth();
  const double dn =
      truth["station"]["northing"].get<double>() - truth0["station"]["northing"].get<double>();
  const double de =
      truth["station"]["easting"].get<double>() - truth0["station"]["easting"].get<double>();
  EXPECT_NEAR(dn, 20 * expected.d_northing, 1e-6);
  EXPECT_NEAR(de, 20 * expected.d_easting, 1e-6);
  EXPECT_NEAR(
      t["region"]["from_northing"].get<double>() - configured["from_northing"].get<double>(), dn,
      0.02);
  EXPECT_NEAR(t["region"]["from_easting"].get<double>() - configured["from_easting"].get<double>(),
              de, 0.02);
  EXPECT_TRUE(t["corridor"]["anchored"].get<bool>());
  EXPECT_NEAR(t["corridor"]["anchor"]["northing"].get<double>(),
              anchor_setup["northing"].get<double>(), 1e-6);

  // GET /advances: one row per set-up after the first, and the day's sum.
  auto adv = http_get(site.serve->port, "/api/v1/advances?station=" + site.station, viewer_token);
  ASSERT_EQ(adv.status, 200);
  const auto doc = adv.doc();
  std::size_t moved = 0;
  double sum = 0.0;
  for (const auto& r : doc["setups"])
    if (r["moved"].get<bool>()) {
      ++moved;
      sum += r["advance"].get<double>();
    }
  EXPECT_EQ(moved, 20u);
  EXPECT_NEAR(sum, 20 * expected.advance, 0.03);
  EXPECT_FALSE(doc["days"].empty());
  EXPECT_EQ(http_get(site.serve->port, "/api/v1/advances?from=yesterday", viewer_token).status,
            400);
  EXPECT_EQ(site.serve->stop(), 0);
}

TEST(E2EAdvance, TwentySupportAdvancesInARow) {
  run_advances(false);
}

TEST(E2EAdvance, TwentySupportAdvancesWithARestartAfterTheTenth) {
  run_advances(true);
}

}  // namespace
}  // namespace gyrorts::e2e

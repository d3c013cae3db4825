// whole_face_test.cpp: the 300 m face with a station near each end (one gyrorts-sim, one
// `gyrorts serve` with both stations on the same target): both stations set up by free station on
// their own gate road's control points, find the shearer and track it, each within 1 cm of the
// truth seen from its own station.
#include "tests/e2e/e2e_harness.hpp"

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

TEST(E2EWholeFace, BothStationsReachTracking) {
  site_options o;
  // The gyro run (300 s of scene time) and the levelling in well under a second each.
  o.scene = {{"time_scale", 1000.0}};
  face_site site(o);
  ASSERT_EQ(site.stations.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(site.flowing(k, 20, seconds(240)))
        << site.scene_stations[k] << " (" << site.stations[k] << ") never tracked";
  }
  if (::testing::Test::HasFailure()) return;

  // One target, tracked by both.
  for (std::size_t k = 0; k < 2; ++k) {
    const auto one =
        http_get(site.serve->port, "/api/v1/stations/" + site.stations[k], viewer_token);
    ASSERT_EQ(one.status, 200) << one.body;
    EXPECT_EQ(one.doc()["state"], "tracking") << site.stations[k];
    EXPECT_EQ(one.doc()["target"], site.target) << site.stations[k];
  }
  ASSERT_EQ(site.serve->stop(), 0);

  // Each station's stored fixes against the truth log's lines of its own instrument.
  for (std::size_t k = 0; k < 2; ++k) {
    const auto rows = db_fixes(site.options.url, site.stations[k]);
    ASSERT_FALSE(rows.empty()) << site.stations[k];
    const auto [error, joined] = median_error(site.sim.truth_log, rows, 0, site.scene_stations[k]);
    EXPECT_GE(joined, 10u) << site.scene_stations[k];
    EXPECT_LT(error, 0.01) << site.scene_stations[k] << ": median error " << error << " m";
  }
}

}  // namespace
}  // namespace gyrorts::e2e

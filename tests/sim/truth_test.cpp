// truth_test.cpp: the truth over time: support advances, history, occlusion, GET /truth's JSON.
#include "drivers/sim/truth.hpp"
#include "sim_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace gyrorts::sim {
namespace {

TEST(Truth, AdvanceMovesTheStationAndWhatMovesWithTheFace) {
  const auto s = test::base();
  truth_model truth(s);
  const auto mover = *truth.find("mover");
  const auto cp = *truth.find("CP");
  const auto before_mover = truth.mark_at(mover, test::at(10.0));
  const auto before_cp = truth.mark_at(cp, test::at(10.0));
  truth.advance(test::at(5.0), 0.8, 0.01, 0.001);
  const double az = geo::deg_to_rad(120.0);
  const auto& st = truth.station_at(test::at(6.0)).position;
  EXPECT_NEAR(st.northing, s.station.position.northing + 0.8 * std::cos(az), 1e-9);
  EXPECT_NEAR(st.easting, s.station.position.easting + 0.8 * std::sin(az), 1e-9);
  EXPECT_NEAR(st.height, s.station.position.height + 0.01, 1e-9);
  EXPECT_NEAR(truth.station_at(test::at(6.0)).orientation, s.station.orientation + 0.001, 1e-12);
  const auto after_mover = truth.mark_at(mover, test::at(10.0));
  EXPECT_NEAR(after_mover.northing - before_mover.northing, 0.8 * std::cos(az), 1e-9);
  EXPECT_NEAR(after_mover.easting - before_mover.easting, 0.8 * std::sin(az), 1e-9);
  const auto after_cp = truth.mark_at(cp, test::at(10.0));
  EXPECT_EQ(after_cp.northing, before_cp.northing);  // the roadway does not advance
  // The past is kept: before the advance the station was where it started.
  EXPECT_EQ(truth.station_at(test::at(4.999)).position.northing, s.station.position.northing);
  EXPECT_EQ(truth.station_history().size(), 2u);
}

TEST(Truth, PrismIsTheMarkPlusTheReflectorHeight) {
  const truth_model truth(test::base());
  const auto t1 = *truth.find("T1");
  EXPECT_NEAR(truth.prism_at(t1, test::at(0)).height - truth.mark_at(t1, test::at(0)).height, 0.1,
              1e-12);
}

TEST(Truth, OcclusionHidesTheMoverNearItsFarEnd) {
  // The leg at (+15, +15) from the station hides the mover on its line E = +30 when
  // 15 |30 - N| / hypot(N, 30) < 0.2, computed here independently.
  const auto s = test::base();
  const truth_model truth(s);
  const auto mover = *truth.find("mover");
  const auto& st = s.station.position;
  for (double t = 0.0; t < 64.0; t += 0.05) {
    const auto p = truth.prism_at(mover, test::at(t));
    const double n = p.northing - st.northing;
    const double e = p.easting - st.easting;
    const double distance = std::abs(15.0 * e - 15.0 * n) / std::hypot(n, e);
    EXPECT_EQ(truth.occluded(st, p, test::at(t)), distance < 0.2) << t;
  }
  EXPECT_NEAR(distance_to_segment(1.0, 1.0, {0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}), 1.0, 1e-12);
  EXPECT_NEAR(distance_to_segment(3.0, 1.0, {0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}), std::sqrt(2.0),
              1e-12);
}

TEST(Truth, JsonHasExactlyTheIssuesKeys) {
  const truth_model truth(test::base());
  const auto j = truth.to_json(test::at(1.0), utc_time{} + std::chrono::seconds(1));
  std::set<std::string> top;
  for (const auto& [k, v] : j.items()) top.insert(k);
  EXPECT_EQ(top, (std::set<std::string>{"t", "station", "stations", "control_points", "targets"}));
  std::set<std::string> station;
  for (const auto& [k, v] : j["station"].items()) station.insert(k);
  EXPECT_EQ(station,
            (std::set<std::string>{"id", "northing", "easting", "height", "orientation_rad"}));
  ASSERT_EQ(j["stations"].size(), 1u);
  EXPECT_EQ(j["stations"][0], j["station"]);
  ASSERT_EQ(j["control_points"].size(), 1u);
  ASSERT_EQ(j["targets"].size(), 3u);
  std::set<std::string> point;
  for (const auto& [k, v] : j["targets"][0].items()) point.insert(k);
  EXPECT_EQ(point, (std::set<std::string>{"id", "northing", "easting", "height"}));
  EXPECT_EQ(j["t"], "1970-01-01T00:00:01.000000Z");
  EXPECT_EQ(j["targets"][0]["id"], "T1");
}

}  // namespace
}  // namespace gyrorts::sim

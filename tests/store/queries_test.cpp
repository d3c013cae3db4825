// queries_test.cpp: the reads behind the API: tracks (range, station, limit, order), GeoJSON,
// analysis inputs, fixes since a seq, events newest last, set-ups, and the site tables.
#include "service/store/queries.hpp"
#include "service/store/fix_writer.hpp"
#include "service/store/site.hpp"
#include "tests/store/record_equality.hpp"
#include "tests/store/test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace gyrorts::store_test {
namespace {

using namespace std::chrono_literals;
using service::store::query_client;
using service::store::track_query;

track_query by_target(std::string target) {
  track_query q;
  q.target = std::move(target);
  return q;
}

// Two stations, 40 fixes each; make_fix alternates the targets by seq parity.
class Queries : public ::testing::Test {
 protected:
  void SetUp() override {
    migrate(db.url());
    service::store::writer_options o;
    o.db_url = db.url();
    o.journal_dir = journal.path();
    o.srid = 4549;
    service::store::fix_writer w(o);
    for (int i = 1; i <= 40; ++i) {
      all.push_back(make_fix("st-1", i));
      all.push_back(make_fix("st-2", i));
    }
    for (const auto& f : all) w.submit(f);
    for (int i = 0; i < 12; ++i) w.submit(make_event("st-1", i));
    w.submit(make_event("st-2", 0));
    for (int i = 1; i <= 3; ++i) w.submit(make_setup("st-1", i));
    w.submit(make_setup("st-2", 1));
    ASSERT_TRUE(w.wait_idle(10s));
  }
  // The expected track, computed from the submitted fixes.
  std::vector<service::fix> expected(const track_query& q) const {
    std::vector<service::fix> out;
    for (const auto& f : all)
      if (f.target == q.target && (!q.station || f.station == *q.station) &&
          (!q.from || f.measured_at >= *q.from) && (!q.to || f.measured_at <= *q.to))
        out.push_back(f);
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
      return std::tie(a.measured_at, a.station, a.seq) < std::tie(b.measured_at, b.station, b.seq);
    });
    if (out.size() > q.limit) out.resize(q.limit);
    return out;
  }
  scratch_db db;
  temp_dir journal;
  std::vector<service::fix> all;
};

TEST_F(Queries, TrackByTargetTimeRangeStationAndLimitOldestFirst) {
  query_client q(db.url());
  const auto t = [&](int seq) {
    return make_fix("st-1", seq).measured_at;
  };
  for (const track_query& tq :
       {track_query{"shearer", std::nullopt, std::nullopt, std::nullopt, 1000},
        track_query{"shearer", std::string("st-2"), t(10), t(30), 1000},
        track_query{"support-42", std::nullopt, t(5), std::nullopt, 7},
        track_query{"shearer", std::nullopt, t(12), t(12), 1000},
        track_query{"nobody", std::nullopt, std::nullopt, std::nullopt, 1000}}) {
    const auto want = expected(tq);
    const auto got = q.track(tq);
    ASSERT_EQ(got.size(), want.size()) << tq.target;
    for (std::size_t i = 0; i < got.size(); ++i) expect_same(got[i], want[i]);
  }
}

TEST_F(Queries, GeoJsonHasEastingNorthingHeightInTheStoredCrs) {
  query_client q(db.url());
  const track_query tq{"shearer", std::string("st-1"), std::nullopt, std::nullopt, 5};
  const auto doc = nlohmann::json::parse(q.track_geojson(tq));
  const auto want = expected(tq);
  EXPECT_EQ(doc["type"], "FeatureCollection");
  EXPECT_EQ(doc["crs"]["properties"]["name"], "EPSG:4549");
  ASSERT_EQ(doc["features"].size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    const auto& feat = doc["features"][i];
    EXPECT_EQ(feat["geometry"]["type"], "Point");
    const auto& c = feat["geometry"]["coordinates"];
    EXPECT_NEAR(c[0].get<double>(), want[i].position.easting, 1e-6);
    EXPECT_NEAR(c[1].get<double>(), want[i].position.northing, 1e-6);
    EXPECT_NEAR(c[2].get<double>(), want[i].position.height, 1e-6);
    const auto& p = feat["properties"];
    EXPECT_EQ(p["seq"], want[i].seq);
    EXPECT_EQ(p["station"], "st-1");
    EXPECT_EQ(p["northing"].get<double>(), want[i].position.northing);
    EXPECT_NEAR(p["sigma_northing"].get<double>(), std::sqrt(want[i].covariance[0]), 1e-15);
    EXPECT_NEAR(p["sigma_height"].get<double>(), std::sqrt(want[i].covariance[8]), 1e-15);
    EXPECT_EQ(p["quality"], want[i].quality);
  }
  const auto measured = doc["features"][0]["properties"]["measured_at"].get<std::string>();
  EXPECT_EQ(measured, "2023-05-17T08:00:03.100123Z");  // make_fix: t0 + 50 ms * 2 + 123 us
  const auto empty = nlohmann::json::parse(q.track_geojson(by_target("nobody")));
  EXPECT_TRUE(empty["features"].is_array());
  EXPECT_TRUE(empty["features"].empty());
}

TEST_F(Queries, AnalysisFixesAreEveryFixOfTheTargetInTheRange) {
  query_client q(db.url());
  const auto from = make_fix("st-1", 3).measured_at, to = make_fix("st-1", 33).measured_at;
  const auto got = q.analysis_fixes("support-42", from, to);
  const auto want = expected({"support-42", std::nullopt, from, to, 100000});
  ASSERT_EQ(got.size(), want.size());
  EXPECT_EQ(got.size(), 2u * 16u);  // odd seqs 3..33 at both stations
  for (std::size_t i = 0; i < got.size(); ++i) expect_same(got[i], want[i]);
}

TEST_F(Queries, FixesSinceASeqForReplay) {
  query_client q(db.url());
  const auto got = q.fixes_since("st-2", 35, 100);
  ASSERT_EQ(got.size(), 5u);
  for (std::size_t i = 0; i < got.size(); ++i)
    expect_same(got[i], make_fix("st-2", 36 + static_cast<int>(i)));
  EXPECT_EQ(q.fixes_since("st-2", 0, 3).back().seq, 3);
  EXPECT_EQ(q.max_seq("st-2"), 40);
  EXPECT_EQ(q.max_seq("none"), 0);
}

TEST_F(Queries, EventsAreTheLatestNewestLast) {
  query_client q(db.url());
  const auto got = q.events("st-1", 5);
  ASSERT_EQ(got.size(), 5u);
  for (int i = 0; i < 5; ++i)
    expect_same(got[static_cast<std::size_t>(i)], make_event("st-1", 7 + i));
  const auto ranged = q.events("st-1", 100, make_event("st-1", 2).t, make_event("st-1", 4).t);
  ASSERT_EQ(ranged.size(), 3u);
  expect_same(ranged[0], make_event("st-1", 2));
}

TEST_F(Queries, SetupsByStationOrAll) {
  query_client q(db.url());
  const auto first = q.setups(std::string("st-1"));
  ASSERT_EQ(first.size(), 3u);
  // Every field, the control point list version and the gyro calibration used included.
  expect_same_but_residuals(first[0], make_setup("st-1", 1));
  expect_same_but_residuals(first[1], make_setup("st-1", 2));
  const auto every = q.setups(std::nullopt);
  ASSERT_EQ(every.size(), 4u);
  for (std::size_t i = 1; i < every.size(); ++i) EXPECT_LE(every[i - 1].t, every[i].t);
}

TEST_F(Queries, TheFusedTrackByTargetAndTimeRangeOldestFirst) {
  service::store::writer_options o;
  o.db_url = db.url();
  o.journal_dir = journal.path();
  o.srid = 4549;
  std::vector<service::target_fix> sent;
  {
    service::store::fix_writer w(o);
    for (int i = 20; i >= 1; --i) sent.push_back(make_target_fix("shearer-1", i));
    sent.push_back(make_target_fix("shearer-2", 5));
    for (const auto& f : sent) w.submit(f);
    ASSERT_TRUE(w.wait_idle(10s));
  }
  query_client q(db.url());
  auto query = by_target("shearer-1");
  query.from = make_target_fix("shearer-1", 5).t;
  query.to = make_target_fix("shearer-1", 12).t;
  const auto got = q.target_track(query);
  ASSERT_EQ(got.size(), 8u);
  for (std::size_t i = 0; i < got.size(); ++i)
    expect_same(got[i], make_target_fix("shearer-1", static_cast<std::int64_t>(5 + i)));
  query.limit = 3;
  EXPECT_EQ(q.target_track(query).size(), 3u);
  EXPECT_TRUE(q.target_track(by_target("nobody")).empty());
}

TEST_F(Queries, AnUnreachableDatabaseIsDbUnavailable) {
  query_client q("postgresql://postgres@127.0.0.1:1/none");
  EXPECT_THROW(q.track(by_target("shearer")), service::store::db_unavailable);
}

TEST_F(Queries, SiteRowsRoundTripAndReplace) {
  service::store::site_rows site;
  site.instruments.push_back(
      {"ts60", "Leica TS60", "SN123", "tcp", "127.0.0.1:7201", 0.5, 0.6, 1.0, 20.0});
  site.stations.push_back({"st-1", "support 12", "ts60", 3800100.25, 500400.125, -510.5, 1.25});
  site.control_points.push_back(
      {"K1", "backsight", 3800000.5, 500300.25, -509.75, 0.001, 0.0015, 0.002, -0.0175, 0.1});
  site.control_points.push_back({"K2", "", 1, 2, 3, 0, 0, 0, 0, 0});
  site.targets.push_back(
      {"shearer", "MG shearer", -0.0344, 0.5, R"({"hz_deg":[10,40]})", R"({"half_width":5})"});
  service::store::save_site(db.url(), site, true);
  auto back = service::store::load_site(db.url());
  ASSERT_EQ(back.control_points.size(), 2u);
  EXPECT_EQ(back.control_points[0].sigma_easting, 0.0015);
  EXPECT_EQ(back.control_points[0].prism_constant, -0.0175);
  EXPECT_EQ(back.instruments.at(0).address, "127.0.0.1:7201");
  EXPECT_EQ(back.stations.at(0).instrument_height, 1.25);
  EXPECT_EQ(nlohmann::json::parse(back.targets.at(0).search_window_json),
            nlohmann::json::parse(site.targets[0].search_window_json));
  site.control_points.pop_back();
  site.control_points[0].northing += 0.5;
  service::store::save_site(db.url(), site, true);
  back = service::store::load_site(db.url());
  ASSERT_EQ(back.control_points.size(), 1u);
  EXPECT_EQ(back.control_points[0].northing, 3800001.0);

  service::store::gyro_calibration_row cal;
  cal.instrument = "ts60";
  cal.calibrated_at = make_setup("x", 1).t;
  cal.gyro_constant = 2.4240684055476695e-4;
  cal.sigma = 1.1e-5;
  cal.runs = 6;
  const auto id = service::store::insert_gyro_calibration(db.url(), cal);
  const auto cals = service::store::gyro_calibrations(db.url(), "ts60");
  ASSERT_EQ(cals.size(), 1u);
  EXPECT_EQ(cals[0].id, id);
  EXPECT_EQ(cals[0].gyro_constant, cal.gyro_constant);
  EXPECT_EQ(cals[0].calibrated_at, cal.calibrated_at);
  EXPECT_EQ(cals[0].runs, 6);
}

}  // namespace
}  // namespace gyrorts::store_test

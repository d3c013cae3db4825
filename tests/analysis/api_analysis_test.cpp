// api_analysis_test.cpp: GET /api/v1/passes, /api/v1/plots/*.svg and
// /api/v1/targets/{id}/availability on a running server with the api's in-memory backend holding a
// shuttling shearer's track.
#include "service/analysis/passes.hpp"
#include "tests/analysis/synthetic_tracks.hpp"
#include "tests/analysis/xml_check.hpp"
#include "tests/api/test_harness.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace gyrorts::testing {
namespace {

namespace http = boost::beast::http;
using api::testing::http_call;
using api::testing::viewer_token;

class AnalysisApi : public ::testing::Test {
 protected:
  void SetUp() override {
    track.station = "s1";
    track.target = "t1";
    track.run(0.05, 99.95, 0.1);
    track.run(99.85, 0.05, 0.1);
    track.run(0.15, 99.95, 0.1);
    for (const auto& f : track.fixes) server.backend().store_only(f);
  }
  api::testing::http_reply get(const std::string& target) {
    return http_call(server.port(), http::verb::get, "/api/v1" + target, viewer_token);
  }
  track_builder track;
  api::testing::running_server server;
};

TEST_F(AnalysisApi, PassesOfATarget) {
  const auto r = get("/passes?target=t1&profile=false");
  ASSERT_EQ(r.status, 200u) << r.body;
  const auto j = r.json();
  ASSERT_EQ(j.at("passes").size(), 3u);
  const auto want = service::split_passes(track.fixes);
  for (std::size_t i = 0; i < 3; ++i) {
    auto expected = service::to_json(want[i], false);
    expected["target"] = "t1";
    EXPECT_EQ(j["passes"][i], expected) << i;
  }
  EXPECT_EQ(j["passes"][1]["direction"], -1);
  // Every configured target when none is named (t2 has no fixes, so no passes).
  EXPECT_EQ(get("/passes").json().at("passes").size(), 3u);
  EXPECT_EQ(get("/passes?target=t1&min_length=150").json().at("passes").size(), 0u);
  EXPECT_EQ(get("/passes?target=t1").json()["passes"][0]["profile"].size(), 100u);
}

TEST_F(AnalysisApi, PlotsAreSvg) {
  for (const char* path : {"/plots/errors.svg?target=t1", "/plots/scatter.svg?target=t1",
                           "/plots/plan.svg", "/plots/plan.svg?target=t1,t2",
                           "/plots/scatter.svg?target=t1&truth_northing=4374040&truth_easting="
                           "482830&truth_height=-470"}) {
    SCOPED_TRACE(path);
    const auto r = get(path);
    ASSERT_EQ(r.status, 200u) << r.body;
    EXPECT_EQ(r.headers[http::field::content_type], "image/svg+xml");
    const auto x = check_xml(r.body);
    EXPECT_TRUE(x.ok) << x.error;
  }
  // The plan view draws the passes' best-fit lines (dashed) and the configured control point.
  const auto plan = check_xml(get("/plots/plan.svg?target=t1").body);
  std::size_t dashed = 0;
  bool cp = false;
  for (const auto& e : plan.elements) {
    dashed += e.attributes.count("stroke-dasharray");
    cp = cp || (e.name == "text" && e.text == "cp1");
  }
  EXPECT_EQ(dashed, 3u);
  EXPECT_TRUE(cp);
}

TEST_F(AnalysisApi, BadQueries) {
  EXPECT_EQ(get("/passes?target=t9").status, 404u);
  EXPECT_EQ(get("/plots/errors.svg?target=t9").status, 404u);
  EXPECT_EQ(get("/passes?target=t1&min_length=0").status, 422u);
  EXPECT_EQ(get("/passes?target=t1&min_length=x").status, 400u);
  EXPECT_EQ(get("/passes?target=t1&profile=maybe").status, 422u);
  EXPECT_EQ(get("/passes?target=t1,").status, 400u);
  EXPECT_EQ(get("/plots/scatter.svg?target=t1&truth_northing=1").status, 422u);
  EXPECT_EQ(
      get("/plots/scatter.svg?target=t1,t2&truth_northing=1&truth_easting=2&truth_height=3").status,
      422u);
  EXPECT_EQ(
      get("/plots/errors.svg?target=t1&from=2024-01-02T00:00:00Z&to=2024-01-01T00:00:00Z").status,
      422u);
  EXPECT_EQ(http_call(server.port(), http::verb::get, "/api/v1/plots/plan.svg").status, 401u);
}

// The track: 2998 fixes 0.5 s apart from 2023-11-14T22:13:20Z, sigma 1 mm on each axis.
TEST_F(AnalysisApi, Availability) {
  auto r = get("/targets/t1/availability");
  ASSERT_EQ(r.status, 200u) << r.body;
  auto j = r.json();
  EXPECT_EQ(j["target"], "t1");
  EXPECT_DOUBLE_EQ(j["window_s"].get<double>(), 1498.5);  // 2997 x 0.5 s
  EXPECT_TRUE(j["fused"].is_null());
  ASSERT_EQ(j["stations"].size(), 1u);
  EXPECT_EQ(j["stations"][0]["source"], "s1");
  EXPECT_EQ(j["stations"][0]["fixes"], 2998);
  EXPECT_DOUBLE_EQ(j["stations"][0]["fraction"].get<double>(), 1.0);  // 0.5 s is not > 0.5 s

  // 0.5 mm: no fix qualifies; all of the window one gap, explained by the coarse fixes.
  j = get("/targets/t1/availability?sigma_h=0.0005").json();
  EXPECT_DOUBLE_EQ(j["stations"][0]["fraction"].get<double>(), 0.0);
  EXPECT_EQ(j["stations"][0]["longest_gap"]["cause"], "precision");
  EXPECT_DOUBLE_EQ(j["stations"][0]["longest_gap"]["duration_s"].get<double>(), 1498.5);
  // 0.4 s: every spacing is a gap.
  j = get("/targets/t1/availability?max_interval=0.4").json();
  EXPECT_EQ(j["stations"][0]["gap_count"], 2997);
  EXPECT_DOUBLE_EQ(j["stations"][0]["fraction"].get<double>(), 0.0);
  // 100 s to 200 s after the first fix: 201 fixes, all of it available.
  j = get("/targets/t1/availability?from=2023-11-14T22:15:00Z&to=2023-11-14T22:16:40Z").json();
  EXPECT_DOUBLE_EQ(j["window_s"].get<double>(), 100.0);
  EXPECT_EQ(j["stations"][0]["fixes"], 201);
  EXPECT_DOUBLE_EQ(j["stations"][0]["fraction"].get<double>(), 1.0);
  // No fix in the range: no stations.
  j = get("/targets/t1/availability?from=2030-01-01T00:00:00Z&to=2030-01-01T01:00:00Z").json();
  EXPECT_EQ(j["stations"].size(), 0u);
  EXPECT_DOUBLE_EQ(j["window_s"].get<double>(), 3600.0);

  // Bad parameters: 400 naming them; an unknown target 404.
  for (const char* bad :
       {"sigma_h=0", "sigma_h=x", "max_interval=-1", "max_interval=100000", "from=yesterday",
        "to=2024-13-01T00:00:00Z", "from=2024-01-02T00:00:00Z&to=2024-01-01T00:00:00Z"}) {
    SCOPED_TRACE(bad);
    const auto b = get(std::string("/targets/t1/availability?") + bad);
    ASSERT_EQ(b.status, 400u) << b.body;
    const std::string name = std::string(bad).substr(0, std::string(bad).find('='));
    EXPECT_NE(b.json()["error"]["message"].get<std::string>().find(name), std::string::npos)
        << b.body;
  }
  EXPECT_EQ(get("/targets/t9/availability").status, 404u);
}

}  // namespace
}  // namespace gyrorts::testing

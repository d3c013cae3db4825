// query_test.cpp: tracks (JSON, GeoJSON), analysis, metrics, routing errors and static files.
#include "service/hub/fix_json.hpp"
#include "tests/api/test_harness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace gyrorts::api::testing {
namespace {

namespace http = boost::beast::http;
using http::verb;

class queries : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int seq = 1; seq <= 10; ++seq)
      server.backend().record(memory_backend::make_fix("s1", "t1", seq));
    for (int seq = 1; seq <= 5; ++seq)
      server.backend().record(memory_backend::make_fix("s2", "t1", seq));
    server.backend().record(memory_backend::make_fix("s1", "t2", 11));
  }
  http_reply get(const std::string& target, const std::string& token = viewer_token) {
    return http_call(server.port(), verb::get, "/api/v1" + target, token);
  }
  running_server server;
};

TEST_F(queries, tracks_of_a_target_oldest_first_with_filters) {
  auto r = get("/tracks?target=t1");
  ASSERT_EQ(r.status, 200u) << r.body;
  const auto fixes = r.json()["fixes"];
  ASSERT_EQ(fixes.size(), 15u);
  EXPECT_EQ(fixes[0], service::fix_to_json(memory_backend::make_fix("s1", "t1", 1)));
  EXPECT_EQ(get("/tracks?target=t1&station=s2").json()["fixes"].size(), 5u);
  EXPECT_EQ(get("/tracks?target=t1&limit=3").json()["fixes"].size(), 3u);
  // seq 3..6 of s1 by time (fix k is measured at epoch + 333 k ms), and s2's 3..5.
  const auto f3 = memory_backend::make_fix("s1", "t1", 3).measured_at;
  const auto f6 = memory_backend::make_fix("s1", "t1", 6).measured_at;
  const auto ranged =
      get("/tracks?target=t1&from=" + service::format_utc(f3) + "&to=" + service::format_utc(f6))
          .json()["fixes"];
  EXPECT_EQ(ranged.size(), 4u + 3u);
}

TEST_F(queries, tracks_as_rfc7946_geojson) {
  auto r = get("/tracks?target=t1&station=s1&format=geojson");
  ASSERT_EQ(r.status, 200u);
  EXPECT_EQ(r.headers[http::field::content_type], "application/geo+json");
  const auto j = r.json();
  EXPECT_EQ(j["type"], "FeatureCollection");
  EXPECT_FALSE(j.contains("crs"));
  ASSERT_EQ(j["features"].size(), 10u);
  const auto f = memory_backend::make_fix("s1", "t1", 1);
  const auto& g = j["features"][0]["geometry"];
  EXPECT_EQ(g["type"], "Point");
  EXPECT_EQ(g["coordinates"], nlohmann::json::array({f.geodetic.longitude, f.geodetic.latitude,
                                                     f.geodetic.ellipsoidal_height}));
  EXPECT_EQ(j["features"][0]["properties"]["seq"], 1);
  EXPECT_EQ(j["features"][0]["properties"]["northing"], f.position.northing);
  EXPECT_FALSE(j["features"][0]["properties"].contains("type"));
}

TEST_F(queries, tracks_as_geojson_in_the_configured_grid) {
  auto r = get("/tracks?target=t1&station=s1&format=geojson-grid");
  ASSERT_EQ(r.status, 200u);
  EXPECT_EQ(r.headers[http::field::content_type], "application/geo+json");
  const auto j = r.json();
  EXPECT_EQ(j["type"], "FeatureCollection");
  EXPECT_EQ(j["crs"]["properties"]["name"], "EPSG:4549");
  ASSERT_EQ(j["features"].size(), 10u);
  const auto f = memory_backend::make_fix("s1", "t1", 1);
  const auto& g = j["features"][0]["geometry"];
  EXPECT_EQ(g["type"], "Point");
  EXPECT_EQ(g["coordinates"],
            nlohmann::json::array({f.position.easting, f.position.northing, f.position.height}));
  EXPECT_EQ(j["features"][0]["properties"]["seq"], 1);
}

TEST_F(queries, tracks_in_an_unknown_format_are_refused_naming_it) {
  for (const char* format : {"xml", "GeoJSON", "geojson-wgs84", ""}) {
    auto r = get(std::string("/tracks?target=t1&format=") + format);
    EXPECT_EQ(r.status, 400u) << format;
    const auto j = r.json();
    EXPECT_EQ(j["error"]["code"], "malformed") << r.body;
    EXPECT_NE(j["error"]["message"].get<std::string>().find("format"), std::string::npos);
    EXPECT_NE(j["error"]["message"].get<std::string>().find(std::string("'") + format + "'"),
              std::string::npos)
        << r.body;
  }
}

TEST_F(queries, tracks_errors) {
  EXPECT_EQ(get("/tracks").status, 400u);
  EXPECT_EQ(get("/tracks?target=").status, 400u);
  EXPECT_EQ(get("/tracks?target=t9").status, 404u);
  EXPECT_EQ(get("/tracks?target=t1&format=xml").status, 400u);
  EXPECT_EQ(get("/tracks?target=t1&from=soon").status, 400u);
  EXPECT_EQ(get("/tracks?target=t1&from=2024-02-01T00:00:00Z&to=2024-01-01T00:00:00Z").status,
            422u);
  EXPECT_EQ(get("/tracks?target=t1&limit=0").status, 422u);
  EXPECT_EQ(get("/tracks?target=t1&limit=100000000000000000000000").status, 422u);
  EXPECT_EQ(get("/tracks?target=t1&limit=1.5").status, 400u);
  server.backend().set_database_up(false);
  EXPECT_EQ(get("/tracks?target=t1").status, 503u);
}

TEST_F(queries, analysis_against_a_truth) {
  const double tn = 4000000.004, te = 500001.0, th = -420.002;
  auto r =
      get("/analysis?target=t1&truth_northing=4000000.004&truth_easting=500001.0"
          "&truth_height=-420.002");
  ASSERT_EQ(r.status, 200u) << r.body;
  // Recomputed here from the same fixes.
  double s3 = 0.0;
  int n = 0;
  for (const auto& f : server.backend().stored()) {
    if (f.target != "t1") continue;
    s3 += std::pow(f.position.northing - tn, 2) + std::pow(f.position.easting - te, 2) +
          std::pow(f.position.height - th, 2);
    ++n;
  }
  const auto j = r.json();
  EXPECT_EQ(j["n"], n);
  EXPECT_NEAR(j["rmse"]["3d"].get<double>(), std::sqrt(s3 / n), 1e-12);
  EXPECT_EQ(get("/analysis?target=t1&truth_northing=1&truth_easting=2").status, 422u);
  EXPECT_EQ(get("/analysis?target=t1&truth_northing=x&truth_easting=2&truth_height=3").status,
            400u);
  EXPECT_EQ(get("/analysis?target=t1").status, 422u);  // no truth given or configured
  EXPECT_EQ(get("/analysis?target=t9&truth_northing=1&truth_easting=2&truth_height=3").status,
            404u);
  EXPECT_EQ(get("/analysis").status, 400u);
}

TEST_F(queries, metrics_in_prometheus_text) {
  http_call(server.port(), verb::post, "/api/v1/stations/s2/commands", operator_token,
            R"({"command":"level"})");
  auto r = get("/metrics");
  ASSERT_EQ(r.status, 200u);
  EXPECT_EQ(r.headers[http::field::content_type].substr(0, 10), "text/plain");
  const std::string& m = r.body;
  EXPECT_NE(m.find("gyrorts_fixes_total{station=\"s1\"} 11\n"), std::string::npos) << m;
  EXPECT_NE(m.find("gyrorts_fixes_total{station=\"s2\"} 5\n"), std::string::npos);
  EXPECT_NE(m.find("gyrorts_fix_latency_seconds_count 16\n"), std::string::npos);
  EXPECT_NE(m.find("gyrorts_fix_latency_seconds_bucket{le=\"+Inf\"} 16\n"), std::string::npos);
  EXPECT_NE(m.find("gyrorts_station_state{station=\"s2\",state=\"levelling\"} 1\n"),
            std::string::npos);
  EXPECT_NE(m.find("gyrorts_db_queue_depth 0\n"), std::string::npos);
  EXPECT_NE(m.find("gyrorts_websocket_clients 0\n"), std::string::npos);
  EXPECT_NE(m.find("gyrorts_test_backend 1\n"), std::string::npos);
  // Every sample line is "name{labels} value" or "name value".
  std::istringstream lines(m);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    EXPECT_NE(line.rfind(' '), std::string::npos) << line;
    EXPECT_EQ(line.substr(0, 8), "gyrorts_") << line;
  }
}

TEST_F(queries, routing_errors_head_and_upgrade_required) {
  auto r = get("/nothing");
  EXPECT_EQ(r.status, 404u);
  EXPECT_EQ(r.error_code(), "not_found");
  r = http_call(server.port(), verb::delete_, "/api/v1/stations", operator_token);
  EXPECT_EQ(r.status, 405u);
  EXPECT_EQ(r.headers[http::field::allow], "GET");
  EXPECT_EQ(http_call(server.port(), verb::post, "/api/v1/control_points", operator_token, "[]")
                .headers[http::field::allow],
            "GET, PUT");
  EXPECT_EQ(get("/stream").status, 426u);
  r = http_call(server.port(), verb::head, "/api/v1/health");
  EXPECT_EQ(r.status, 200u);
  EXPECT_TRUE(r.body.empty());
  EXPECT_EQ(r.headers[http::field::content_length], std::to_string(get("/health").body.size()));
  EXPECT_EQ(get("/openapi.json", "").json()["openapi"], "3.1.0");
}

TEST_F(queries, the_dashboard_is_served_at_the_root) {
  auto r = http_call(server.port(), verb::get, "/");
  ASSERT_EQ(r.status, 200u);
  std::ifstream in(std::string(GYRORTS_SOURCE_DIR) + "/api/dashboard/index.html");
  std::stringstream file;
  file << in.rdbuf();
  EXPECT_EQ(r.body, file.str());
  EXPECT_EQ(r.headers[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_EQ(http_call(server.port(), verb::get, "/index.html").body, file.str());
  EXPECT_EQ(http_call(server.port(), verb::get, "/no-such-file.js").status, 404u);
  EXPECT_EQ(http_call(server.port(), verb::get, "/../../etc/passwd").status, 404u);
  EXPECT_EQ(http_call(server.port(), verb::get, "/%2e%2e/%2e%2e/etc/passwd").status, 404u);
  EXPECT_EQ(http_call(server.port(), verb::post, "/", "", "x").status, 405u);
}

}  // namespace
}  // namespace gyrorts::api::testing

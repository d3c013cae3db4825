// rest_test.cpp: every REST endpoint against the real server, and each of its error statuses.
#include "service/hub/fix_json.hpp"
#include "tests/api/test_harness.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gyrorts::api::testing {
namespace {

namespace http = boost::beast::http;
using http::verb;

class rest : public ::testing::Test {
 protected:
  running_server server;
  http_reply get(const std::string& target, const std::string& token = viewer_token) {
    return http_call(server.port(), verb::get, "/api/v1" + target, token);
  }
  http_reply send(verb method, const std::string& target, const std::string& body,
                  const std::string& token = operator_token) {
    return http_call(server.port(), method, "/api/v1" + target, token, body);
  }
  http_reply command(const std::string& station, const nlohmann::json& body) {
    return send(verb::post, "/stations/" + station + "/commands", body.dump());
  }
};

TEST_F(rest, health_reports_database_and_station_states_without_a_token) {
  auto r = get("/health", "");
  ASSERT_EQ(r.status, 200u);
  auto j = r.json();
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["database"]["up"], true);
  EXPECT_EQ(j["stations"],
            nlohmann::json::parse(R"([{"id":"s1","state":"idle"},{"id":"s2","state":"idle"}])"));
  server.backend().set_database_up(false);
  server.backend().set_state("s2", "tracking");
  j = get("/health").json();
  EXPECT_EQ(j["status"], "degraded");
  EXPECT_EQ(j["database"]["up"], false);
  EXPECT_EQ(j["database"]["queue_depth"], 3);
  EXPECT_EQ(j["stations"][1]["state"], "tracking");
}

TEST_F(rest, stations_and_one_station) {
  server.backend().record(memory_backend::make_fix("s1", "t1", 4));
  auto list = get("/stations");
  ASSERT_EQ(list.status, 200u);
  ASSERT_EQ(list.json()["stations"].size(), 2u);
  auto r = get("/stations/s1");
  ASSERT_EQ(r.status, 200u);
  const auto j = r.json();
  EXPECT_EQ(j["id"], "s1");
  EXPECT_EQ(j["state"], "idle");
  EXPECT_EQ(j["instrument"]["name"], "TS60-GYRO");
  EXPECT_EQ(j["instrument"]["firmware"], "1.51.1");
  // CSV_GetDeviceConfig's numbers in words: class 600 and 0x80C (motor, ATR, PowerSearch).
  EXPECT_EQ(j["instrument"]["device_class"]["code"], 600);
  EXPECT_EQ(j["instrument"]["device_class"]["name"], "Viva TS 1\"");
  EXPECT_EQ(j["instrument"]["options"],
            nlohmann::json::array({"motorised", "atr", "power_search"}));
  EXPECT_EQ(j["setup"]["id"], 7);
  EXPECT_DOUBLE_EQ(j["setup"]["sigma"]["northing"].get<double>(), std::sqrt(4e-6));
  EXPECT_DOUBLE_EQ(j["setup"]["sigma"]["omega_arcsec"].get<double>(),
                   std::sqrt(1e-8) * 180.0 / std::acos(-1.0) * 3600.0);
  EXPECT_EQ(j["last_fix"], service::fix_to_json(memory_backend::make_fix("s1", "t1", 4)));
  EXPECT_TRUE(j["attention"].is_null());
  EXPECT_TRUE(get("/stations/s2").json()["instrument"].is_null());
  EXPECT_EQ(get("/stations/s2").json()["attention"], "no target to search");
  auto missing = get("/stations/nope");
  EXPECT_EQ(missing.status, 404u);
  EXPECT_EQ(missing.error_code(), "unknown_station");
}

TEST_F(rest, commands_move_the_state_or_are_refused_naming_it) {
  auto r = command("s1", {{"command", "level"}});
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_EQ(r.json()["state"], "levelling");
  EXPECT_EQ(server.backend().last_command().role, "operator");
  EXPECT_EQ(server.backend().last_command().actor, "olga");

  r = command("s1", {{"command", "track"}});
  EXPECT_EQ(r.status, 409u);
  EXPECT_EQ(r.error_code(), "invalid_in_state");
  EXPECT_NE(r.json()["error"]["message"].get<std::string>().find("levelling"), std::string::npos);
  EXPECT_EQ(server.backend().state_of("s1"), "levelling");  // refused: nothing changed

  EXPECT_EQ(command("nope", {{"command", "level"}}).status, 404u);
  EXPECT_EQ(send(verb::post, "/stations/s1/commands", "{not json").status, 400u);
  EXPECT_EQ(send(verb::post, "/stations/s1/commands", "[1,2]").status, 400u);
  EXPECT_EQ(command("s1", {{"cmd", "level"}}).status, 400u);
  EXPECT_EQ(command("s1", {{"command", 12}}).status, 400u);
  EXPECT_EQ(command("s1", {{"command", "fly"}}).status, 422u);
  EXPECT_EQ(command("s1", {{"command", "search_target"}}).status, 422u);
  EXPECT_EQ(command("s1", {{"command", "search_target"}, {"target", 5}}).status, 400u);
  server.backend().set_state("s1", "set_up");
  auto unknown = command("s1", {{"command", "search_target"}, {"target", "t9"}});
  EXPECT_EQ(unknown.status, 404u);
  EXPECT_EQ(unknown.error_code(), "unknown_target");
  r = command("s1", {{"command", "search_target"}, {"target", "t2"}});
  EXPECT_EQ(r.json()["state"], "searching_target");
  EXPECT_EQ(server.backend().last_command().target, "t2");
  EXPECT_EQ(command("s1", {{"command", "auto"}}).json()["state"], "searching_target");
  EXPECT_TRUE(get("/stations/s1").json()["automatic"].get<bool>());
}

TEST_F(rest, events_with_limits) {
  command("s1", {{"command", "level"}});
  command("s1", {{"command", "orient"}});
  auto r = get("/stations/s1/events");
  ASSERT_EQ(r.status, 200u);
  auto events = r.json()["events"];
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1]["state"], "orienting");
  EXPECT_EQ(events[1]["from"], "levelling");
  EXPECT_EQ(events[1]["role"], "operator");
  EXPECT_EQ(get("/stations/s1/events?limit=1").json()["events"][0]["state"], "orienting");
  EXPECT_EQ(get("/stations/s1/events?limit=0").status, 422u);
  EXPECT_EQ(get("/stations/s1/events?limit=1000000").status, 422u);
  EXPECT_EQ(get("/stations/s1/events?limit=abc").status, 400u);
  EXPECT_EQ(get("/stations/zz/events").status, 404u);
  server.backend().set_database_up(false);
  auto down = get("/stations/s1/events");
  EXPECT_EQ(down.status, 503u);
  EXPECT_EQ(down.error_code(), "db_unavailable");
}

TEST_F(rest, control_points_and_targets_are_read_and_replaced_with_validation) {
  EXPECT_EQ(get("/control_points").json()["control_points"][0]["id"], "cp1");
  const nlohmann::json points = nlohmann::json::parse(
      R"([{"id":"cp2","northing":4000200.5,"easting":500010.25,"height":-418.0}])");
  auto r = send(verb::put, "/control_points", points.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_EQ(get("/control_points").json()["control_points"], points);
  EXPECT_EQ(
      send(verb::put, "/control_points", nlohmann::json{{"control_points", points}}.dump()).status,
      200u);
  EXPECT_EQ(send(verb::put, "/control_points", "[{").status, 400u);
  EXPECT_EQ(send(verb::put, "/control_points", R"({"points":[]})").status, 400u);
  EXPECT_EQ(
      send(verb::put, "/control_points", R"([{"id":"a","northing":"1","easting":2,"height":3}])")
          .status,
      400u);
  EXPECT_EQ(
      send(verb::put, "/control_points", R"([{"id":"a","northing":1e300,"easting":2,"height":3}])")
          .status,
      422u);
  EXPECT_EQ(send(verb::put, "/control_points", points.dump(), viewer_token).status, 403u);
  EXPECT_EQ(get("/control_points").json()["control_points"], points);  // refusals changed nothing

  EXPECT_EQ(get("/targets").json()["targets"].size(), 2u);
  r = send(verb::put, "/targets", R"([{"id":"t1"},{"id":"t3","prism_constant":0.0}])");
  ASSERT_EQ(r.status, 200u);
  EXPECT_EQ(get("/targets").json()["targets"][1]["id"], "t3");
  EXPECT_EQ(send(verb::put, "/targets", R"([{"id":""}])").status, 422u);
  EXPECT_EQ(send(verb::put, "/targets", R"("t1")").status, 400u);
}

TEST_F(rest, setups_all_and_per_station) {
  auto r = get("/setups");
  ASSERT_EQ(r.status, 200u);
  EXPECT_EQ(r.json()["setups"].size(), 1u);
  EXPECT_EQ(get("/setups?station=s1").json()["setups"][0]["method"], "backsight");
  EXPECT_TRUE(get("/setups?station=s2").json()["setups"].empty());
  EXPECT_EQ(get("/setups?station=zz").status, 404u);
}

TEST_F(rest, the_fused_track_of_a_target) {
  service::target_fix f;
  f.target = "t1";
  f.seq = 7;
  f.t = std::chrono::sys_days(std::chrono::year(2026) / 12 / 20) + std::chrono::hours(1);
  f.position = {4000100.5, 500050.25, -420.0};
  f.geodetic = {36.1, std::nan(""), -400.0};
  f.covariance = {9e-6, 0, 0, 0, 16e-6, 0, 0, 0, 4e-6};
  f.velocity = {0.25, 0.0, -0.01};
  f.stations = {"s1", "s2"};
  f.updated_by = "s2";
  server.backend().record_target_fix(f);
  auto later = f;
  later.seq = 8;
  later.t += std::chrono::seconds(10);
  server.backend().record_target_fix(later);

  auto r = get("/targets/t1/track");
  ASSERT_EQ(r.status, 200u) << r.body;
  const auto doc = r.json();
  EXPECT_EQ(doc["target"], "t1");
  ASSERT_EQ(doc["fixes"].size(), 2u);
  const auto& j = doc["fixes"][0];
  EXPECT_EQ(j["type"], "target");
  EXPECT_EQ(j["seq"], 7);
  EXPECT_EQ(j["t"], "2026-12-20T01:00:00.000000Z");
  EXPECT_EQ(j["northing"], 4000100.5);
  EXPECT_TRUE(j["longitude"].is_null());  // not known
  EXPECT_NEAR(j["sigma"]["northing"].get<double>(), 0.003, 1e-12);
  EXPECT_NEAR(j["sigma"]["easting"].get<double>(), 0.004, 1e-12);
  EXPECT_NEAR(j["sigma"]["horizontal"].get<double>(), 0.005, 1e-12);  // sqrt(9e-6 + 16e-6)
  EXPECT_EQ(j["stations"], nlohmann::json::array({"s1", "s2"}));
  EXPECT_EQ(j["updated_by"], "s2");

  EXPECT_EQ(get("/targets/t1/track?from=2026-12-20T01:00:05Z").json()["fixes"].size(), 1u);
  EXPECT_EQ(get("/targets/t1/track?limit=1").json()["fixes"].size(), 1u);
  EXPECT_EQ(get("/targets/t2/track").json()["fixes"].size(), 0u);
  const auto unknown = get("/targets/zz/track");
  EXPECT_EQ(unknown.status, 404u);
  EXPECT_NE(unknown.body.find("zz"), std::string::npos);
  EXPECT_EQ(get("/targets/t1/track?from=yesterday").status, 400u);
  server.backend().set_database_up(false);
  EXPECT_EQ(get("/targets/t1/track").status, 503u);
}

}  // namespace
}  // namespace gyrorts::api::testing

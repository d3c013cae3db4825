// auth_test.cpp: every route of the table, with no token, a bad one, a viewer's and an operator's.
#include "api/routes.hpp"
#include "tests/api/test_harness.hpp"

#include <gtest/gtest.h>

namespace gyrorts::api::testing {
namespace {

namespace http = boost::beast::http;

// A request to `r` that the route accepts once authorised.
struct probe {
  std::string target;
  std::string body;
};

probe probe_for(const route& r) {
  probe p;
  p.target = std::string(api_prefix) + std::string(r.pattern);
  // {id}: a station, or a target under /targets (as the OpenAPI walk does).
  if (const auto at = p.target.find("{id}"); at != std::string::npos)
    p.target.replace(at, 4, r.pattern.starts_with("/targets/") ? "t1" : "s1");
  if (r.pattern == "/tracks") p.target += "?target=t1";
  if (r.pattern == "/analysis")
    p.target += "?target=t1&truth_northing=1&truth_easting=2&truth_height=3";
  if (const auto at = p.target.find("{n}"); at != std::string::npos) p.target.replace(at, 3, "1");
  if (r.method == http::verb::post) p.body = R"({"command":"reset"})";
  if (r.operation_id == std::string_view("startGyroCalibration")) p.body = R"({"runs":5})";
  if (r.pattern == "/control_points" && r.method == http::verb::put)
    p.body = R"([{"id":"cp1","northing":1,"easting":2,"height":3}])";
  if (r.pattern == "/targets" && r.method == http::verb::put) p.body = R"([{"id":"t1"}])";
  return p;
}

unsigned call(std::uint16_t port, const route& r, const std::string& token) {
  const probe p = probe_for(r);
  if (r.handler == nullptr) {  // the stream: a WebSocket upgrade
    return ws_client(port, p.target, token).handshake_status();
  }
  return http_call(port, r.method, p.target, token, p.body).status;
}

unsigned ok_status(const route& r) {
  if (r.operation_id == std::string_view("startGyroCalibration")) return 202u;
  return r.handler == nullptr ? 101u : 200u;
}

TEST(auth_on_every_route, tokens_and_roles) {
  running_server server;
  for (const auto& r : routes()) {
    const std::string name = std::string(http::to_string(r.method)) + " " + std::string(r.pattern);
    SCOPED_TRACE(name);
    switch (r.needed) {
      case access::open:
        EXPECT_EQ(call(server.port(), r, ""), ok_status(r));
        EXPECT_EQ(call(server.port(), r, "wrong"), ok_status(r));
        break;
      case access::read:
        EXPECT_EQ(call(server.port(), r, ""), 401u);
        EXPECT_EQ(call(server.port(), r, "wrong"), 401u);
        EXPECT_EQ(call(server.port(), r, viewer_token), ok_status(r));
        EXPECT_EQ(call(server.port(), r, operator_token), ok_status(r));
        break;
      case access::write:
        EXPECT_EQ(call(server.port(), r, ""), 401u);
        EXPECT_EQ(call(server.port(), r, "wrong"), 401u);
        EXPECT_EQ(call(server.port(), r, viewer_token), 403u);
        EXPECT_EQ(call(server.port(), r, operator_token), ok_status(r));
        break;
    }
  }
}

TEST(auth_on_every_route, anonymous_reads_when_allowed_but_never_writes) {
  server_config config = test_config();
  config.allow_anonymous_reads = true;
  running_server server(config);
  for (const auto& r : routes()) {
    SCOPED_TRACE(std::string(http::to_string(r.method)) + " " + std::string(r.pattern));
    if (r.needed == access::write) {
      EXPECT_EQ(call(server.port(), r, ""), 401u);
    } else {
      EXPECT_EQ(call(server.port(), r, ""), ok_status(r));
      if (r.needed == access::read) {
        EXPECT_EQ(call(server.port(), r, "wrong"), 401u);
      }
    }
  }
}

TEST(auth_on_every_route, the_access_token_parameter_counts_on_the_stream_only) {
  running_server server;
  const std::string q = std::string("?access_token=") + viewer_token;
  EXPECT_EQ(http_call(server.port(), http::verb::get, "/api/v1/stations" + q).status, 401u);
  EXPECT_EQ(ws_client(server.port(), "/api/v1/stream" + q).handshake_status(), 101u);
  // When both are given the header is the one checked.
  EXPECT_EQ(ws_client(server.port(), "/api/v1/stream" + q, "wrong").handshake_status(), 401u);
  for (const auto& line : server.log_lines()) EXPECT_EQ(line.find(viewer_token), std::string::npos);
}

}  // namespace
}  // namespace gyrorts::api::testing

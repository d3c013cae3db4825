// routes.hpp: the route table of /api/v1 (method, path pattern, access, handler) and matching.
#pragma once

#include "api/auth.hpp"
#include "api/backend.hpp"
#include "api/metrics.hpp"
#include "api/request_target.hpp"
#include "api/server_config.hpp"

#include <boost/asio/awaitable.hpp>
#include <boost/beast/http/verb.hpp>

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::api {

inline constexpr std::string_view api_prefix = "/api/v1";

struct request_context {
  backend& service;
  const server_config& config;
  const api_counters& counters;
  const request_target& target;
  std::string_view body;
  std::vector<std::string> params;  // the {…} segments of the pattern, in order
  principal who;
};

struct api_response {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
};

using handler_fn = boost::asio::awaitable<service::result<api_response>> (*)(request_context&);

struct route {
  boost::beast::http::verb method;
  std::string_view pattern;  // below api_prefix, e.g. "/stations/{id}"
  access needed;
  std::string_view operation_id;  // the OpenAPI operationId
  handler_fn handler;             // nullptr for the WebSocket stream (the connection handles it)
};

// Every route the server has; the OpenAPI document is checked against this table.
std::span<const route> routes();

struct route_match {
  const route* found = nullptr;                   // method and path matched
  std::vector<std::string> params;                // when found
  std::vector<boost::beast::http::verb> allowed;  // path matched, method did not (405)
};

// `segments` are the decoded path segments after "api", "v1".
route_match match_route(boost::beast::http::verb method, std::span<const std::string> segments);

// A JSON 200 (or `status`) response.
api_response json_response(const nlohmann::json& body, unsigned status = 200);

}  // namespace gyrorts::api

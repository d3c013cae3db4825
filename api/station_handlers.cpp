// station_handlers.cpp: health, metrics, the OpenAPI document, stations, events and commands.
#include "api/handlers.hpp"
#include "api/openapi.hpp"
#include "drivers/geocom/device_config.hpp"
#include "service/hub/fix_json.hpp"

#include <algorithm>
#include <array>

namespace gyrorts::api::handlers {

using service::errc;
using service::failure;

namespace {

constexpr std::array<std::string_view, 13> known_commands{
    "level",         "orient", "search_control_point",
    "accept",        "refuse", "register",
    "search_target", "track",  "stop",
    "auto",          "manual", "moved",
    "reset"};

nlohmann::json instrument_to_json(const drivers::identity& id) {
  nlohmann::json j = {
      {"name", id.name},
      {"serial", id.serial},
      {"sw_version", id.sw_version},
      {"firmware", id.firmware.empty() ? nlohmann::json() : nlohmann::json(id.firmware)},
      {"device_class", nullptr},
      {"options", nullptr}};
  if (id.device_class)
    j["device_class"] = {{"code", *id.device_class},
                         {"name", geocom::device_class_name(*id.device_class)}};
  if (id.device_options) j["options"] = geocom::device_option_names(*id.device_options);
  return j;
}

// In the configuration's words (stations[].gyro, stations[].levelling).
nlohmann::json capabilities_to_json(const drivers::capabilities& c) {
  return {{"gyro", c.gyro ? "geocom-extension" : "none"},
          {"levelling", c.levelling_device ? "geocom-extension" : "compensator"},
          {"power_search", c.power_search},
          {"lock", c.lock}};
}

}  // namespace

service::result<nlohmann::json> parse_body(std::string_view body) {
  // Bounded nesting: deeper documents would make later recursive walks (dump) unbounded.
  constexpr int max_depth = 64;
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        return failure{errc::malformed, "the body is nested deeper than 64 levels"};
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  auto parsed = nlohmann::json::parse(body, nullptr, false);
  if (parsed.is_discarded()) return failure{errc::malformed, "the body is not valid JSON"};
  return parsed;
}

nlohmann::json station_to_json(const station_view& view) {
  return {
      {"id", view.id},
      {"state", view.state},
      {"automatic", view.automatic},
      {"target", view.target.empty() ? nlohmann::json(nullptr) : nlohmann::json(view.target)},
      {"setup", view.setup ? service::setup_to_json(*view.setup) : nlohmann::json(nullptr)},
      {"last_fix", view.last_fix ? service::fix_to_json(*view.last_fix) : nlohmann::json(nullptr)},
      {"instrument",
       view.instrument ? instrument_to_json(*view.instrument) : nlohmann::json(nullptr)},
      {"capabilities",
       view.capabilities ? capabilities_to_json(*view.capabilities) : nlohmann::json(nullptr)},
      {"attention",
       view.attention.empty() ? nlohmann::json(nullptr) : nlohmann::json(view.attention)},
      {"calibration", view.calibration.is_null() ? nlohmann::json(nullptr) : view.calibration},
  };
}

reply health(request_context& ctx) {
  const health_view h = ctx.service.health();
  nlohmann::json stations = nlohmann::json::array();
  for (const auto& s : h.stations) stations.push_back({{"id", s.id}, {"state", s.state}});
  co_return json_response({
      {"status", h.database_up ? "ok" : "degraded"},
      {"database", {{"up", h.database_up}, {"queue_depth", h.db_queue_depth}}},
      {"stations", std::move(stations)},
  });
}

reply openapi(request_context&) {
  co_return api_response{200, "application/json", std::string(openapi_document())};
}

reply metrics(request_context& ctx) {
  co_return api_response{
      200, "text/plain; version=0.0.4; charset=utf-8",
      render_metrics(ctx.service.hub().stats(), ctx.service.health(), ctx.counters,
                     ctx.service.extra_metrics(), ctx.service.mqtt_stats())};
}

reply stations(request_context& ctx) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : ctx.service.stations()) list.push_back(station_to_json(s));
  co_return json_response({{"stations", std::move(list)}});
}

reply station(request_context& ctx) {
  auto view = ctx.service.station(ctx.params.at(0));
  if (!view) co_return view.error();
  co_return json_response(station_to_json(*view));
}

reply station_events(request_context& ctx) {
  const auto limit =
      ctx.target.query.get_int("limit", 1, static_cast<std::int64_t>(ctx.config.max_event_limit));
  if (!limit) co_return limit.error();
  auto events = co_await ctx.service.station_events(ctx.params.at(0),
                                                    static_cast<std::size_t>(limit->value_or(100)));
  if (!events) co_return events.error();
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : *events) list.push_back(service::event_record_to_json(e));
  co_return json_response({{"station", ctx.params.at(0)}, {"events", std::move(list)}});
}

reply station_command(request_context& ctx) {
  auto body = parse_body(ctx.body);
  if (!body) co_return body.error();
  if (!body->is_object()) co_return failure{errc::malformed, "the body must be a JSON object"};
  const auto cmd = body->find("command");
  if (cmd == body->end() || !cmd->is_string()) {
    co_return failure{errc::malformed, "'command' (a string) is required"};
  }
  const auto name = cmd->get<std::string>();
  if (std::find(known_commands.begin(), known_commands.end(), name) == known_commands.end()) {
    co_return failure{errc::invalid_value, "unknown command '" + name + "'"};
  }
  command_request request;
  request.station = ctx.params.at(0);
  request.command = name;
  if (const auto t = body->find("target"); t != body->end() && !t->is_null()) {
    if (!t->is_string()) co_return failure{errc::malformed, "'target' must be a string"};
    request.target = t->get<std::string>();
    if (request.target->empty()) co_return failure{errc::invalid_value, "'target' is empty"};
  }
  if (name == "search_target" && !request.target) {
    co_return failure{errc::invalid_value, "search_target needs 'target'"};
  }
  request.body = std::move(*body);
  request.role = std::string(to_string(ctx.who.access_role));
  request.actor = ctx.who.name;
  auto state = co_await ctx.service.command(request);
  if (!state) co_return state.error();
  co_return json_response(
      {{"station", request.station}, {"command", request.command}, {"state", *state}});
}

}  // namespace gyrorts::api::handlers

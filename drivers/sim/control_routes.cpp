// control_routes.cpp: GET /truth, /status, /scene; POST /station/advance, /fault/*, /params.
#include "drivers/sim/control_routes.hpp"

#include "drivers/sim/scene_error.hpp"

#include <nlohmann/json.hpp>

namespace gyrorts::sim {
namespace {

control_answer json_answer(int status, const nlohmann::json& body) {
  return {status, body.dump()};
}

control_answer error_answer(int status, const std::string& key, const std::string& message) {
  return json_answer(status, {{"error", message}, {"key", key}});
}

// The query value of `name` in "a=1&b=2", if present.
std::optional<std::string> query_value(std::string_view query, std::string_view name) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const auto part = query.substr(0, amp);
    const auto eq = part.find('=');
    if (part.substr(0, eq) == name) {
      return percent_decode(eq == std::string_view::npos ? "" : part.substr(eq + 1));
    }
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

nlohmann::json parse_body(std::string_view body) {
  if (body.find_first_not_of(" \t\r\n") == std::string_view::npos) return nlohmann::json::object();
  auto doc = nlohmann::json::parse(body, nullptr, false);
  if (doc.is_discarded()) throw scene_error("/", "the body is not valid JSON");
  if (!doc.is_object()) throw scene_error("/", "the body must be a JSON object");
  return doc;
}

control_answer get_truth(simulator& sim, std::string_view query) {
  sim_time t = sim.now();
  utc_time utc = sim.clock().to_utc(t);
  if (const auto value = query_value(query, "t")) {
    const auto parsed = parse_iso8601(*value);
    if (!parsed) return error_answer(400, "t", "t must be an ISO 8601 time with a zone");
    utc = *parsed;
    t = sim.clock().from_utc(utc);
  }
  return json_answer(200, sim.engine().truth().to_json(t, utc));
}

control_answer get_status(simulator& sim) {
  const sim_time now = sim.now();
  auto status = sim.engine().status(now);
  status["t"] = format_iso8601(sim.clock().to_utc(now));
  status["boot"] = format_iso8601(sim.clock().boot_utc());
  status["client_connected"] = sim.connected();
  status["connections"] = sim.connections();
  status["requests"] = sim.requests();
  status["truth_log_lines"] = sim.log().lines();
  const auto& f = sim.faults();
  status["stalled"] = f.stall_until > now;
  status["garbage_queued"] = f.garbage.size();
  return json_answer(200, status);
}

control_answer post_advance(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  std::optional<double> distance;
  if (r.has("distance_m")) distance = r.required_number("distance_m", 0.0, 100.0);
  r.finish();
  const sim_time now = sim.now();
  sim.engine().advance(now, distance);
  const auto truth = sim.engine().truth().to_json(now, sim.clock().to_utc(now));
  return json_answer(200, {{"t", truth["t"]}, {"station", truth["station"]}});
}

control_answer post_stall(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  const double seconds = r.required_number("seconds", 0.0, 3600.0);
  r.finish();
  const sim_time until = sim.now() + from_seconds(seconds);
  sim.faults().stall_until = std::max(sim.faults().stall_until, until);
  return json_answer(200, {{"until", format_iso8601(sim.clock().to_utc(until))}});
}

control_answer post_garbage(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  const auto mode = r.string("mode", "line");
  r.finish();
  garbage_mode m;
  if (mode == "line") {
    m = garbage_mode::line;
  } else if (mode == "noise") {
    m = garbage_mode::noise;
  } else if (mode == "overlong") {
    m = garbage_mode::overlong;
  } else {
    return error_answer(400, "/mode", "mode must be \"line\", \"noise\" or \"overlong\"");
  }
  sim.faults().garbage.push_back(m);
  return json_answer(200, {{"queued", sim.faults().garbage.size()}});
}

control_answer post_reboot(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  const double busy = r.number("busy_s", 10.0, 0.0, 86400.0);
  r.finish();
  const sim_time now = sim.now();
  sim.engine().reboot(now, busy);
  const sim_time until = now + from_seconds(busy / sim.engine().current_scene().time_scale);
  return json_answer(200, {{"busy_until", format_iso8601(sim.clock().to_utc(until))}});
}

control_answer post_params(simulator& sim, const nlohmann::json& body) {
  nlohmann::json applied = nlohmann::json::array();
  for (const auto& [name, value] : body.items()) {
    if (!is_runtime_section(name)) {
      return error_answer(400, "/" + name, "cannot change while running");
    }
    applied.push_back(name);
  }
  auto document = sim.document();
  document.merge_patch(body);
  const scene updated = parse_scene(document);  // throws scene_error naming the key
  sim.engine().apply_params(sim.now(), updated);
  sim.set_document(std::move(document));
  return json_answer(200, {{"applied", applied}});
}

}  // namespace

std::string percent_decode(std::string_view text) {
  const auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size()) {
      const int hi = hex(text[i + 1]), lo = hex(text[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out.push_back(static_cast<char>(hi * 16 + lo));
        i += 2;
        continue;
      }
    }
    out.push_back(text[i]);
  }
  return out;
}

control_answer route_control(simulator& sim, std::string_view method, std::string_view target,
                             std::string_view body) {
  const auto q = target.find('?');
  const std::string_view path = target.substr(0, q);
  const std::string_view query = q == std::string_view::npos ? "" : target.substr(q + 1);
  const bool get = method == "GET";
  const bool post = method == "POST";
  try {
    if (path == "/truth" || path == "/status" || path == "/scene") {
      if (!get) return error_answer(405, "", "use GET");
      if (path == "/truth") return get_truth(sim, query);
      if (path == "/status") return get_status(sim);
      return json_answer(200, sim.document());
    }
    if (path == "/station/advance" || path == "/fault/drop" || path == "/fault/stall" ||
        path == "/fault/garbage" || path == "/fault/reboot" || path == "/params") {
      if (!post) return error_answer(405, "", "use POST");
      const auto json = parse_body(body);
      if (path == "/station/advance") return post_advance(sim, json);
      if (path == "/fault/drop") {
        field_reader(json, "").finish();
        return json_answer(200, {{"dropped", sim.drop_client()}});
      }
      if (path == "/fault/stall") return post_stall(sim, json);
      if (path == "/fault/garbage") return post_garbage(sim, json);
      if (path == "/fault/reboot") return post_reboot(sim, json);
      return post_params(sim, json);
    }
    return error_answer(404, "", "no such endpoint: " + std::string(path));
  } catch (const scene_error& e) {
    return error_answer(400, e.key(), e.what());
  }
}

}  // namespace gyrorts::sim

// control_routes.cpp: GET /truth, /status, /scene; POST /station/advance, /fault/*, /params. An
// advance or a fault names its station ("station") unless the scene has only one.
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

std::string station_list(const simulator& sim) {
  std::string out;
  for (std::size_t i = 0; i < sim.station_count(); ++i) {
    out += (i ? ", " : "") + sim.station_id(i);
  }
  return out;
}

// The station a request names (`station`), or the scene's only one. A scene of several stations
// needs the name: a fault or an advance of the wrong instrument would go unnoticed.
std::size_t station_of(const simulator& sim, const field_reader& r) {
  if (r.has("station")) {
    const std::string id = r.required_string("station");
    if (const auto i = sim.find_station(id)) return *i;
    throw scene_error(r.key_of("station"),
                      "no station \"" + id + "\" in the scene (" + station_list(sim) + ")");
  }
  if (sim.station_count() == 1) return 0;
  throw scene_error(r.key_of("station"), "the scene has " + std::to_string(sim.station_count()) +
                                             " stations (" + station_list(sim) + "): name one");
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
  return json_answer(200, sim.truth().to_json(t, utc));
}

// One station's instrument and link.
nlohmann::json station_status(simulator& sim, std::size_t station, sim_time now) {
  auto status = sim.engine(station).status(now);
  status["client_connected"] = sim.connected(station);
  status["connections"] = sim.connections(station);
  status["requests"] = sim.requests(station);
  const auto& f = sim.faults(station);
  status["stalled"] = f.stall_until > now;
  status["garbage_queued"] = f.garbage.size();
  return status;
}

// The first station's fields at the top (as for a scene of one), and every station in `stations`.
control_answer get_status(simulator& sim) {
  const sim_time now = sim.now();
  auto status = station_status(sim, 0, now);
  status["t"] = format_iso8601(sim.clock().to_utc(now));
  status["boot"] = format_iso8601(sim.clock().boot_utc());
  status["truth_log_lines"] = sim.log().lines();
  status["stations"] = nlohmann::json::array();
  for (std::size_t i = 0; i < sim.station_count(); ++i) {
    auto entry = station_status(sim, i, now);
    entry["id"] = sim.station_id(i);
    entry["serial"] = sim.engine(i).current_scene().identity.serial;
    status["stations"].push_back(std::move(entry));
  }
  return json_answer(200, status);
}

control_answer post_advance(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  const std::size_t station = station_of(sim, r);
  std::optional<double> distance;
  if (r.has("distance_m")) distance = r.required_number("distance_m", 0.0, 100.0);
  r.finish();
  const sim_time now = sim.now();
  sim.engine(station).advance(now, distance);
  return json_answer(200, {{"t", format_iso8601(sim.clock().to_utc(now))},
                           {"station", sim.truth().station_json(station, now)}});
}

control_answer post_drop(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  const std::size_t station = station_of(sim, r);
  r.finish();
  return json_answer(200, {{"dropped", sim.drop_client(station)}});
}

control_answer post_stall(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  const std::size_t station = station_of(sim, r);
  const double seconds = r.required_number("seconds", 0.0, 3600.0);
  r.finish();
  const sim_time until = sim.now() + from_seconds(seconds);
  auto& faults = sim.faults(station);
  faults.stall_until = std::max(faults.stall_until, until);
  return json_answer(200, {{"until", format_iso8601(sim.clock().to_utc(until))}});
}

control_answer post_garbage(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  const std::size_t station = station_of(sim, r);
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
  sim.faults(station).garbage.push_back(m);
  return json_answer(200, {{"queued", sim.faults(station).garbage.size()}});
}

control_answer post_reboot(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  const std::size_t station = station_of(sim, r);
  const double busy = r.number("busy_s", 10.0, 0.0, 86400.0);
  r.finish();
  const sim_time now = sim.now();
  auto& engine = sim.engine(station);
  engine.reboot(now, busy);
  const sim_time until = now + from_seconds(busy / engine.current_scene().time_scale);
  return json_answer(200, {{"busy_until", format_iso8601(sim.clock().to_utc(until))}});
}

// A support that slips: the station moves and its instrument does not notice (no tilt change, no
// lock loss). At most 10 m in each axis.
control_answer post_shift(simulator& sim, const nlohmann::json& body) {
  const field_reader r(body, "");
  const std::size_t station = station_of(sim, r);
  const double dn = r.number("north_m", 0.0, -10.0, 10.0);
  const double de = r.number("east_m", 0.0, -10.0, 10.0);
  const double dh = r.number("height_m", 0.0, -10.0, 10.0);
  r.finish();
  const sim_time now = sim.now();
  sim.engine(station).shift(now, dn, de, dh);
  return json_answer(200, {{"t", format_iso8601(sim.clock().to_utc(now))},
                           {"station", sim.truth().station_json(station, now)}});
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
  sim.apply_params(updated);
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
        path == "/fault/garbage" || path == "/fault/reboot" || path == "/fault/shift" ||
        path == "/params") {
      if (!post) return error_answer(405, "", "use POST");
      const auto json = parse_body(body);
      if (path == "/station/advance") return post_advance(sim, json);
      if (path == "/fault/drop") return post_drop(sim, json);
      if (path == "/fault/stall") return post_stall(sim, json);
      if (path == "/fault/garbage") return post_garbage(sim, json);
      if (path == "/fault/reboot") return post_reboot(sim, json);
      if (path == "/fault/shift") return post_shift(sim, json);
      return post_params(sim, json);
    }
    return error_answer(404, "", "no such endpoint: " + std::string(path));
  } catch (const scene_error& e) {
    return error_answer(400, e.key(), e.what());
  }
}

}  // namespace gyrorts::sim

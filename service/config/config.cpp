// config.cpp: parsing and validation of the service configuration.
#include "service/config/config.hpp"

#include "drivers/json/field_reader.hpp"
#include "service/mqtt/topics.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace gyrorts::service {
namespace {

using drivers::field_reader;

std::chrono::milliseconds millis(const field_reader& r, std::string_view name,
                                 std::chrono::milliseconds fallback) {
  return std::chrono::milliseconds(r.integer(name, fallback.count(), 0, 3'600'000));
}

point_sigma parse_sigma(const field_reader& r) {
  point_sigma s;
  s.northing = r.number("northing", 0.0, 0.0, 10.0);
  s.easting = r.number("easting", 0.0, 0.0, 10.0);
  s.height = r.number("height", 0.0, 0.0, 10.0);
  r.finish();
  return s;
}

control_point_config parse_control_point(const field_reader& r) {
  control_point_config cp;
  cp.id = r.required_string("id");
  cp.northing = r.required_number("northing", -1e8, 1e8);
  cp.easting = r.required_number("easting", -1e8, 1e8);
  cp.height = r.required_number("height", -12000.0, 9000.0);
  cp.sigma = parse_sigma(r.object("sigma"));
  cp.prism_constant = r.number("prism_constant", 0.0, -1.0, 1.0);
  cp.reflector_height = r.number("reflector_height", 0.0, -10.0, 10.0);
  r.finish();
  return cp;
}

target_config parse_target(const field_reader& r) {
  target_config t;
  t.id = r.required_string("id");
  t.prism_constant = r.number("prism_constant", 0.0, -1.0, 1.0);
  t.reflector_height = r.number("reflector_height", 0.0, -10.0, 10.0);
  const auto region = r.object("region");
  t.region.from_northing = region.required_number("from_northing", -1e8, 1e8);
  t.region.from_easting = region.required_number("from_easting", -1e8, 1e8);
  t.region.to_northing = region.required_number("to_northing", -1e8, 1e8);
  t.region.to_easting = region.required_number("to_easting", -1e8, 1e8);
  t.region.half_width = region.number("half_width", 5.0, 0.01, 1000.0);
  t.region.min_height = region.number("min_height", -12000.0, -12000.0, 9000.0);
  t.region.max_height = region.number("max_height", 9000.0, -12000.0, 9000.0);
  if (t.region.min_height > t.region.max_height)
    throw config_error(region.key_of("min_height"), "must not exceed max_height");
  t.region.follows = region.string("follows", "station");
  if (t.region.follows != "station" && t.region.follows != "fixed")
    throw config_error(region.key_of("follows"), "must be \"station\" or \"fixed\"");
  region.finish();
  const auto expected = r.object("expected");
  if (r.has("expected")) {
    t.expected_northing = expected.required_number("northing", -1e8, 1e8);
    t.expected_easting = expected.required_number("easting", -1e8, 1e8);
    t.expected_height = expected.required_number("height", -12000.0, 9000.0);
    expected.finish();
  }
  r.finish();
  return t;
}

// The link's keys (transport, host, port, device, baud, parity) onto `in`, whose values are the
// defaults: the file's instrument block and a command-line override read them alike.
void parse_link(const field_reader& r, instrument_config& in) {
  in.transport = r.string("transport", "tcp");
  if (in.transport != "tcp" && in.transport != "serial")
    throw config_error(r.key_of("transport"), "must be \"tcp\" or \"serial\"");
  in.host = r.string("host", in.host);
  in.port = static_cast<std::uint16_t>(r.integer("port", in.port, 1, 65535));
  in.device = r.string("device", "");
  if (in.transport == "serial" && in.device.empty())
    throw config_error(r.key_of("device"), "is required for the serial transport");
  in.baud = static_cast<unsigned>(r.integer("baud", in.baud, 1200, 921600));
  in.parity = r.string("parity", in.parity);
  if (in.parity != "none" && in.parity != "even" && in.parity != "odd")
    throw config_error(r.key_of("parity"), "must be none, even or odd");
}

}  // namespace

std::span<const instrument_timeout_key> instrument_timeout_keys() {
  static constexpr instrument_timeout_key keys[] = {
      {"request_timeout_ms", &instrument_timeouts::request},
      {"measure_timeout_ms", &instrument_timeouts::measure},
      {"search_timeout_ms", &instrument_timeouts::search},
      {"power_search_timeout_ms", &instrument_timeouts::power_search},
      {"levelling_timeout_ms", &instrument_timeouts::levelling},
      {"north_seek_timeout_ms", &instrument_timeouts::north_seek},
  };
  return keys;
}

namespace {

instrument_config parse_instrument(const field_reader& r) {
  instrument_config in;
  parse_link(r, in);
  in.latency = millis(r, "latency_ms", in.latency);
  if (r.has("tracking_latency_ms"))
    in.tracking_latency = millis(r, "tracking_latency_ms", in.latency);
  for (const auto& t : instrument_timeout_keys())
    in.timeouts.*t.field = millis(r, t.key, in.timeouts.*t.field);
  in.angle_sigma_arcsec = r.number("angle_sigma_arcsec", in.angle_sigma_arcsec, 0.01, 100.0);
  in.distance_sigma_mm = r.number("distance_sigma_mm", in.distance_sigma_mm, 0.01, 100.0);
  in.distance_sigma_ppm = r.number("distance_sigma_ppm", in.distance_sigma_ppm, 0.0, 100.0);
  in.compensator_range_arcsec =
      r.number("compensator_range_arcsec", in.compensator_range_arcsec, 1.0, 3600.0);
  in.trace = r.string("trace", "");
  in.trace_max_bytes = static_cast<std::uint64_t>(
      r.integer("trace_max_bytes", static_cast<long long>(in.trace_max_bytes), 65536, 1LL << 30));
  r.finish();
  return in;
}

std::vector<std::string> parse_ids(const field_reader& r, std::string_view name) {
  std::vector<std::string> ids;
  const auto& list = r.array(name);
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_string() || list[i].get<std::string>().empty())
      throw config_error(r.key_of(name) + "/" + std::to_string(i), "must be a non-empty id");
    ids.push_back(list[i].get<std::string>());
  }
  return ids;
}

resetup_config parse_resetup(const field_reader& r) {
  resetup_config c;
  c.north_seek = r.string("north_seek", c.north_seek);
  if (c.north_seek != "when_needed" && c.north_seek != "always")
    throw config_error(r.key_of("north_seek"), "must be \"when_needed\" or \"always\"");
  c.gyro_check_every_setups =
      static_cast<int>(r.integer("gyro_check_every_setups", c.gyro_check_every_setups, 0, 100000));
  c.gyro_check_every_hours =
      r.number("gyro_check_every_hours", c.gyro_check_every_hours, 0.0, 24.0 * 366);
  r.finish();
  return c;
}

station_config parse_station(const field_reader& r) {
  station_config s;
  s.id = r.required_string("id");
  s.instrument = parse_instrument(r.object("instrument"));
  const auto approx = r.object("approximate");
  s.approx_northing = approx.required_number("northing", -1e8, 1e8);
  s.approx_easting = approx.required_number("easting", -1e8, 1e8);
  s.approx_height = approx.required_number("height", -12000.0, 9000.0);
  s.approx_tolerance = approx.number("tolerance", s.approx_tolerance, 0.01, 1000.0);
  approx.finish();
  s.instrument_height = r.number("instrument_height", 0.0, -10.0, 10.0);
  s.gyro_constant_arcsec = r.number("gyro_constant_arcsec", 0.0, -36000.0, 36000.0);
  s.gyro_sigma_arcsec = r.number("gyro_sigma_arcsec", s.gyro_sigma_arcsec, 0.1, 36000.0);
  s.control_points = parse_ids(r, "control_points");
  if (s.control_points.empty())
    throw config_error(r.key_of("control_points"), "needs at least one control point");
  s.targets = parse_ids(r, "targets");
  s.setup_method = r.string("setup_method", s.setup_method);
  if (s.setup_method != "backsight" && s.setup_method != "free_station")
    throw config_error(r.key_of("setup_method"), "must be \"backsight\" or \"free_station\"");
  if (s.setup_method == "free_station" && s.control_points.size() < 2)
    throw config_error(r.key_of("control_points"), "free_station needs two or more");
  s.gyro = r.string("gyro", s.gyro);
  if (s.gyro != "auto" && s.gyro != "geocom-extension" && s.gyro != "none")
    throw config_error(r.key_of("gyro"), "must be \"auto\", \"geocom-extension\" or \"none\"");
  // Without a gyro the orientation comes from the directions to two control points or more.
  if (s.gyro == "none" && s.control_points.size() < 2)
    throw config_error(r.key_of("control_points"),
                       "station \"" + s.id + "\" has no gyro (" + r.key_of("gyro") +
                           " is \"none\"), so it orients from control points: it needs two or "
                           "more, for a free station");
  s.levelling = r.string("levelling", s.levelling);
  if (s.levelling != "auto" && s.levelling != "geocom-extension" && s.levelling != "compensator")
    throw config_error(r.key_of("levelling"),
                       "must be \"auto\", \"geocom-extension\" or \"compensator\"");
  s.search_window_deg = r.number("search_window_deg", s.search_window_deg, 0.01, 360.0);
  s.reacquire_window_deg = r.number("reacquire_window_deg", s.reacquire_window_deg, 0.01, 90.0);
  s.rate_hz = r.number("rate_hz", s.rate_hz, 0.1, 20.0);
  s.automatic = r.boolean("automatic", s.automatic);
  s.tilt_jump_arcsec = r.number("tilt_jump_arcsec", s.tilt_jump_arcsec, 1.0, 36000.0);
  s.distance_tolerance = r.number("distance_tolerance", s.distance_tolerance, 0.001, 100.0);
  s.direction_tolerance_deg =
      r.number("direction_tolerance_deg", s.direction_tolerance_deg, 0.0001, 90.0);
  s.track_duration = std::chrono::seconds(r.integer("track_duration_s", 0, 0, 86400 * 365));
  s.max_control_point_failures =
      static_cast<int>(r.integer("max_control_point_failures", 5, 1, 1000));
  s.kalman_process_noise = r.number("kalman_process_noise", s.kalman_process_noise, 1e-6, 100.0);
  s.link_check = std::chrono::milliseconds(
      static_cast<std::int64_t>(1000.0 * r.number("link_check_s", 5.0, 0.0, 3600.0)));
  s.resetup = parse_resetup(r.object("resetup"));
  r.finish();
  return s;
}

database_config parse_database(const field_reader& r) {
  database_config d;
  d.url = r.string("url", "");
  d.journal_dir = r.string("journal_dir", d.journal_dir);
  d.batch_rows = static_cast<std::size_t>(r.integer("batch_rows", 500, 1, 100000));
  d.batch_interval = millis(r, "batch_interval_ms", d.batch_interval);
  d.queue_capacity = static_cast<std::size_t>(r.integer("queue_capacity", 100000, 16, 10000000));
  r.finish();
  return d;
}

api_config parse_api(const field_reader& r) {
  api_config a;
  a.listen = r.string("listen", a.listen);
  a.allow_anonymous_reads = r.boolean("allow_anonymous_reads", false);
  a.anonymous_reads_beyond_loopback = r.boolean("anonymous_reads_beyond_loopback", false);
  a.dashboard_dir = r.string("dashboard_dir", "");
  a.max_body_bytes = static_cast<std::size_t>(r.integer("max_body_bytes", 1 << 20, 1024, 1 << 28));
  a.max_connections = static_cast<std::size_t>(r.integer("max_connections", 512, 1, 100000));
  const auto size = [&r](std::string_view key, std::size_t fallback, long long min, long long max) {
    return static_cast<std::size_t>(r.integer(key, static_cast<long long>(fallback), min, max));
  };
  a.max_header_bytes = size("max_header_bytes", a.max_header_bytes, 1024, 1 << 20);
  a.request_timeout = millis(r, "request_timeout_ms", a.request_timeout);
  a.idle_timeout = millis(r, "idle_timeout_ms", a.idle_timeout);
  a.handler_timeout = millis(r, "handler_timeout_ms", a.handler_timeout);
  a.stream_write_timeout = millis(r, "stream_write_timeout_ms", a.stream_write_timeout);
  a.stream_idle_timeout = millis(r, "stream_idle_timeout_ms", a.stream_idle_timeout);
  a.stream_send_buffer_bytes =
      size("stream_send_buffer_bytes", a.stream_send_buffer_bytes, 0, 1 << 26);
  a.stream_queue = size("stream_queue", a.stream_queue, 1, 1 << 22);
  const bool replay_count_given = r.has("replay_memory");
  const bool replay_span_given = r.has("replay_memory_seconds");
  a.replay_memory = replay_count_given ? size("replay_memory", 8192, 1, 1 << 24) : 0;
  a.replay_memory_seconds = std::chrono::seconds(
      r.integer("replay_memory_seconds", a.replay_memory_seconds.count(), 1, 86400));
  if (replay_count_given && !replay_span_given) a.replay_memory_seconds = std::chrono::seconds(0);
  a.stream_replay_limit = size("stream_replay_limit", a.stream_replay_limit, 1, 1 << 26);
  a.max_track_limit = size("max_track_limit", a.max_track_limit, 1, 1 << 26);
  a.max_event_limit = size("max_event_limit", a.max_event_limit, 1, 1 << 24);
  const auto& tokens = r.array("tokens");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const field_reader t(tokens[i], r.key_of("tokens") + "/" + std::to_string(i));
    token_config tc;
    tc.token = t.required_string("token");
    tc.role = t.required_string("role");
    if (tc.role != "viewer" && tc.role != "operator")
      throw config_error(t.key_of("role"), "must be \"viewer\" or \"operator\"");
    tc.name = t.string("name", "");
    t.finish();
    if (!seen.insert(tc.token).second) throw config_error(t.key_of("token"), "is duplicated");
    a.tokens.push_back(std::move(tc));
  }
  r.finish();
  return a;
}

mqtt_config parse_mqtt(const field_reader& r, const site_config& site) {
  mqtt_config m;
  m.url = r.required_string("url");
  try {
    m.broker = drivers::mqtt::parse_broker_url(m.url);
  } catch (const std::invalid_argument& e) {
    throw config_error(r.key_of("url"), e.what());
  }
  m.ca_file = r.string("ca_file", "");
  if (!m.ca_file.empty() && !m.broker.tls)
    throw config_error(r.key_of("ca_file"), "is for mqtts:// only (the url is mqtt://)");
  m.client_id = r.string("client_id", "gyrorts-" + site.id);
  if (m.client_id.empty() || m.client_id.size() > 65535)
    throw config_error(r.key_of("client_id"), "must be 1..65535 bytes");
  m.username = r.string("username", "");
  m.password = r.string("password", "");
  if (!m.password.empty() && m.username.empty())
    throw config_error(r.key_of("password"), "needs a username");
  m.topic_prefix = r.string("topic_prefix", m.topic_prefix);
  if (const auto p = mqtt::topic_prefix_problem(m.topic_prefix); !p.empty())
    throw config_error(r.key_of("topic_prefix"), p);
  m.qos = static_cast<int>(r.integer("qos", m.qos, 0, 1));
  // libmosquitto takes 5 s or more; the MQTT field holds 65535 s at most.
  m.keepalive_s = static_cast<int>(r.integer("keepalive_s", m.keepalive_s, 5, 65535));
  m.outbox_size = static_cast<std::size_t>(
      r.integer("outbox_size", static_cast<long long>(m.outbox_size), 16, 10'000'000));
  r.finish();
  return m;
}

fusion_config parse_fusion(const field_reader& r) {
  fusion_config f;
  auto& p = f.params;
  f.enabled = r.boolean("enabled", f.enabled);
  p.process_noise = r.number("process_noise", p.process_noise, 1e-4, 100.0);
  p.reorder_window = r.number("reorder_window_s", p.reorder_window, 0.0, 10.0);
  p.station_timeout = r.number("station_timeout_s", p.station_timeout, 0.1, 600.0);
  p.max_gap = r.number("max_gap_s", p.max_gap, 0.1, 3600.0);
  const auto setup_errors = r.string("setup_errors", "estimated");
  if (setup_errors != "estimated" && setup_errors != "independent")
    throw config_error(r.key_of("setup_errors"), "must be \"estimated\" or \"independent\"");
  p.estimate_setup_errors = setup_errors == "estimated";
  if (r.has("consistency")) {
    const auto c = r.object("consistency");
    auto& k = p.consistency;
    k.pair_window = c.number("pair_window_s", k.pair_window, 0.0, 10.0);
    k.threshold = c.number("chi_square", k.threshold, 0.1, 1e6);
    k.window =
        static_cast<std::size_t>(c.integer("window", static_cast<long long>(k.window), 1, 10000));
    k.alert_after = static_cast<std::size_t>(c.integer(
        "alert_after", static_cast<long long>(k.alert_after), 1, static_cast<long long>(k.window)));
    k.clear_below =
        static_cast<std::size_t>(c.integer("clear_below", static_cast<long long>(k.clear_below), 1,
                                           static_cast<long long>(k.alert_after)));
    c.finish();
  }
  r.finish();
  return f;
}

template <class T, class Parse>
std::vector<T> parse_list(const nlohmann::json& list, const std::string& key, Parse parse) {
  if (!list.is_array()) throw config_error(key, "must be an array");
  std::vector<T> out;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string item_key = key + "/" + std::to_string(i);
    T item = parse(field_reader(list[i], item_key));
    if (!ids.insert(item.id).second) throw config_error(item_key + "/id", "is duplicated");
    out.push_back(std::move(item));
  }
  return out;
}

}  // namespace

std::vector<control_point_config> parse_control_points(const nlohmann::json& list,
                                                       const std::string& key) {
  return parse_list<control_point_config>(list, key, parse_control_point);
}

std::vector<target_config> parse_targets(const nlohmann::json& list, const std::string& key) {
  return parse_list<target_config>(list, key, parse_target);
}

const control_point_config* service_config::find_control_point(std::string_view id) const {
  for (const auto& cp : control_points)
    if (cp.id == id) return &cp;
  return nullptr;
}

std::vector<std::string> service_config::shared_targets() const {
  std::vector<std::string> out;
  for (const auto& t : targets) {
    std::size_t n = 0;
    for (const auto& s : stations)
      if (std::find(s.targets.begin(), s.targets.end(), t.id) != s.targets.end()) ++n;
    if (n >= 2) out.push_back(t.id);
  }
  return out;
}

const target_config* service_config::find_target(std::string_view id) const {
  for (const auto& t : targets)
    if (t.id == id) return &t;
  return nullptr;
}

service_config parse_config(const nlohmann::json& document) {
  const field_reader root(document, "");
  service_config c;
  c.site = drivers::read_site(root.object("site"));
  if (const auto p = mqtt::topic_level_problem(c.site.id); !p.empty())
    throw config_error("/site/id", p);
  c.database = parse_database(root.object("database"));
  c.api = parse_api(root.object("api"));
  if (root.has("mqtt")) c.mqtt = parse_mqtt(root.object("mqtt"), c.site);
  if (root.has("fusion")) c.fusion = parse_fusion(root.object("fusion"));
  c.control_points = parse_control_points(root.array("control_points"), "/control_points");
  c.targets = parse_targets(root.array("targets"), "/targets");
  c.stations = parse_list<station_config>(root.array("stations"), "/stations", parse_station);
  if (c.stations.empty()) throw config_error("/stations", "needs at least one station");
  for (std::size_t i = 0; i < c.stations.size(); ++i) {
    const auto& s = c.stations[i];
    const std::string key = "/stations/" + std::to_string(i);
    for (std::size_t j = 0; j < s.control_points.size(); ++j)
      if (!c.find_control_point(s.control_points[j]))
        throw config_error(key + "/control_points/" + std::to_string(j),
                           "unknown control point \"" + s.control_points[j] + "\"");
    for (std::size_t j = 0; j < s.targets.size(); ++j)
      if (!c.find_target(s.targets[j]))
        throw config_error(key + "/targets/" + std::to_string(j),
                           "unknown target \"" + s.targets[j] + "\"");
    if (c.mqtt) {
      if (const auto p = mqtt::topic_level_problem(s.id); !p.empty())
        throw config_error(key + "/id", p + ": with /mqtt the id names the station's topics");
      if (s.id == mqtt::service_level)
        throw config_error(key + "/id",
                           "\"service\" is the level of the service's own MQTT status topic");
      if (s.id == mqtt::target_level)
        throw config_error(key + "/id", "\"target\" is the level of the fused tracks' MQTT topics");
    }
    for (std::size_t j = 0; j < i && !s.instrument.trace.empty(); ++j)
      if (c.stations[j].instrument.trace == s.instrument.trace)
        throw config_error(key + "/instrument/trace",
                           "is the trace of station \"" + c.stations[j].id + "\" too");
  }
  // A fused track's MQTT topic is {prefix}/{site}/target/{id}.
  if (c.mqtt && c.fusion.enabled)
    for (std::size_t i = 0; i < c.targets.size(); ++i) {
      const auto shared = c.shared_targets();
      if (std::find(shared.begin(), shared.end(), c.targets[i].id) == shared.end()) continue;
      if (const auto p = mqtt::topic_level_problem(c.targets[i].id); !p.empty())
        throw config_error("/targets/" + std::to_string(i) + "/id",
                           p + ": with /mqtt the id of a fused target names its topic");
    }
  root.finish();
  return c;
}

void override_link(instrument_config& instrument, const nlohmann::json& link,
                   const std::string& key) {
  const field_reader r(link, key);
  instrument_config updated = instrument;
  parse_link(r, updated);
  r.finish();
  instrument = std::move(updated);
}

service_config load_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw config_error(path, "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    throw config_error(path, std::string("is not valid JSON: ") + e.what());
  }
  service_config config = parse_config(document);
  resolve_paths(config, std::filesystem::absolute(path).parent_path());
  return config;
}

void resolve_paths(service_config& config, const std::filesystem::path& folder) {
  const auto resolve = [&folder](std::string& value) {
    if (value.empty() || std::filesystem::path(value).is_absolute()) return;
    value = (folder / value).lexically_normal().string();
  };
  resolve(config.database.journal_dir);
  resolve(config.api.dashboard_dir);
  for (auto& station : config.stations) resolve(station.instrument.trace);
  if (config.mqtt) resolve(config.mqtt->ca_file);
}

nlohmann::json to_json(const control_point_config& cp) {
  return {{"id", cp.id},
          {"northing", cp.northing},
          {"easting", cp.easting},
          {"height", cp.height},
          {"sigma",
           {{"northing", cp.sigma.northing},
            {"easting", cp.sigma.easting},
            {"height", cp.sigma.height}}},
          {"prism_constant", cp.prism_constant},
          {"reflector_height", cp.reflector_height}};
}

nlohmann::json to_json(const target_config& t) {
  nlohmann::json j{{"id", t.id},
                   {"prism_constant", t.prism_constant},
                   {"reflector_height", t.reflector_height},
                   {"region",
                    {{"from_northing", t.region.from_northing},
                     {"from_easting", t.region.from_easting},
                     {"to_northing", t.region.to_northing},
                     {"to_easting", t.region.to_easting},
                     {"half_width", t.region.half_width},
                     {"min_height", t.region.min_height},
                     {"max_height", t.region.max_height},
                     {"follows", t.region.follows}}}};
  if (t.expected_northing)
    j["expected"] = {{"northing", *t.expected_northing},
                     {"easting", *t.expected_easting},
                     {"height", *t.expected_height}};
  return j;
}

}  // namespace gyrorts::service

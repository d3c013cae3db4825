// e2e_harness.hpp: gyrorts-sim, `gyrorts serve` and PostgreSQL as the end-to-end tests run them:
// scenes and configs derived from the demo face, unique station ids, tokens, start and restart.
#pragma once

#include "tests/e2e/e2e_clients.hpp"
#include "tests/e2e/e2e_process.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

namespace gyrorts::e2e {

inline constexpr const char* operator_token = "e2e-operator-5c1d";
inline constexpr const char* viewer_token = "e2e-viewer-a82e";

// GYRORTS_TEST_DB_URL; a test without PostgreSQL fails here.
inline std::string db_url() {
  const auto url = env("GYRORTS_TEST_DB_URL");
  if (url.empty())
    throw std::runtime_error("GYRORTS_TEST_DB_URL is not set (scripts/test sets it)");
  return url;
}

// A station id no other test (or earlier run) uses: the tests share one database.
inline std::string unique_id(const std::string& what) {
  static std::atomic<int> counter{0};
  const auto now = std::chrono::duration_cast<std::chrono::milliseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  return "e2e-" + what + "-" + std::to_string(getpid()) + "-" + std::to_string(now % 100000000) +
         "-" + std::to_string(counter++);
}

inline json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return json::parse(text.str(), nullptr, true, true);
}
inline void write_json_file(const std::filesystem::path& path, const json& doc) {
  std::ofstream(path) << doc.dump(2);
}

// The demo scene (config/scenes/demo-face.json) with the instrument able to measure at `rate_hz`;
// `static_target`: the shearer stands still at its start (for accuracy against one truth point).
inline json demo_scene(double rate_hz = 20, bool static_target = false) {
  auto scene =
      read_json_file(std::filesystem::path(GYRORTS_SOURCE_DIR) / "config/scenes/demo-face.json");
  scene["rts"]["max_rate_hz"] = std::max(rate_hz, scene["rts"].value("max_rate_hz", 10.0));
  if (static_target) {
    auto& path = scene["targets"][0]["path"];
    path["speed_mps"] = 1e-6;
    path["accel_mps2"] = 0.0;
  }
  return scene;
}

// The two-station face (config/scenes/face-300m-two-stations.json) with its instruments able to
// measure at `rate_hz`.
inline json face_scene(double rate_hz = 20) {
  auto scene = read_json_file(std::filesystem::path(GYRORTS_SOURCE_DIR) /
                              "config/scenes/face-300m-two-stations.json");
  scene["rts"]["max_rate_hz"] = std::max(rate_hz, scene["rts"].value("max_rate_hz", 10.0));
  return scene;
}

// gyrorts-sim on ephemeral loopback ports (one per station of the scene) with a truth log.
class sim_process {
 public:
  sim_process(const scratch_dir& dir, const std::string& name, const json& scene)
      : truth_log(dir / (name + "-truth.jsonl")) {
    const auto scene_path = dir / (name + "-scene.json");
    write_json_file(scene_path, scene);
    child_ = std::make_unique<child>(
        "gyrorts-sim", GYRORTS_E2E_SIM_BIN,
        std::vector<std::string>{"--scene", scene_path.string(), "--listen", "127.0.0.1:0",
                                 "--control", "127.0.0.1:0", "--truth-log", truth_log.string()});
    const auto line = child_->read_line(std::chrono::seconds(60));
    if (!line) throw std::runtime_error("gyrorts-sim printed no ports");
    const auto ports = json::parse(*line);
    geocom_port = ports.at("geocom_port").get<std::uint16_t>();
    control_port = ports.at("control_port").get<std::uint16_t>();
    if (ports.contains("geocom_ports"))
      for (const auto& [id, port] : ports["geocom_ports"].items())
        geocom_ports[id] = port.get<std::uint16_t>();
  }
  // The GeoCOM port of the scene's station `station` (its id in the scene).
  std::uint16_t port_of(const std::string& station) const {
    const auto it = geocom_ports.find(station);
    if (it == geocom_ports.end()) throw std::runtime_error("gyrorts-sim has no station " + station);
    return it->second;
  }
  // POST to the control endpoint (faults, advance); the HTTP status.
  int control(const std::string& path, const json& body = json::object()) {
    return http_post(control_port, path, body.dump()).status;
  }
  json truth() { return http_get(control_port, "/truth").doc(); }
  int stop() { return child_->stop(SIGTERM); }

  std::filesystem::path truth_log;
  std::uint16_t geocom_port = 0;  // the first station's
  std::uint16_t control_port = 0;
  std::map<std::string, std::uint16_t> geocom_ports;  // by the scene's station id

 private:
  std::unique_ptr<child> child_;
};

// One station of a service config.
struct station_spec {
  std::string id;
  std::uint16_t geocom_port = 0;
};

// The sections every test config shares, on a shipped config `doc`: the journal in `dir`, listening
// on 127.0.0.1:0, the e2e tokens and a site id of its own; `api`, `database` and `site` are merged
// into those sections.
inline void test_sections(json& doc, const scratch_dir& dir, const json& api, const json& database,
                          const json& site) {
  doc["database"] = {{"journal_dir", (dir / "journal").string()}};
  if (database.is_object()) doc["database"].update(database);
  doc["api"]["listen"] = "127.0.0.1:0";
  doc["api"]["dashboard_dir"] = (image_root() / "api/dashboard").string();
  doc["api"]["tokens"] =
      json::array({{{"token", operator_token}, {"role", "operator"}, {"name", "e2e operator"}},
                   {{"token", viewer_token}, {"role", "viewer"}, {"name", "e2e viewer"}}});
  if (api.is_object()) doc["api"].update(api);
  // A site of its own: the tests share one database, where a site's control points and targets
  // last across starts (a stored edit wins over the file).
  doc["site"]["id"] = unique_id("site");
  if (site.is_object()) doc["site"].update(site);
}

// The service config for the demo face: `stations` (each a copy of the demo's face-1 on its own
// simulator), one target `target_id`, tracking at `rate_hz`, listening on 127.0.0.1:0, the journal
// in `dir`, the e2e tokens and a site id of its own. `api`, `database` and `site` are merged into
// those sections.
inline json demo_config(const scratch_dir& dir, const std::vector<station_spec>& stations,
                        const std::string& target_id, double rate_hz, const json& api = {},
                        const json& database = {}, const json& site = {}) {
  auto doc = read_json_file(std::filesystem::path(GYRORTS_SOURCE_DIR) / "config/demo-face.json");
  test_sections(doc, dir, api, database, site);
  doc["targets"][0]["id"] = target_id;
  const auto face = doc["stations"][0];
  doc["stations"] = json::array();
  for (const auto& s : stations) {
    auto st = face;
    st["id"] = s.id;
    st["instrument"]["port"] = s.geocom_port;
    st["targets"] = json::array({target_id});
    st["rate_hz"] = rate_hz;
    doc["stations"].push_back(st);
  }
  return doc;
}

// The service config of the two-station face (config/face-300m-two-stations.json): its stations
// in order (face-1, then face-2) under the ids and ports of `stations`, each with the shipped
// settings (approximate position, control points, free station), both tracking the one target
// `target_id` at `rate_hz`; the other sections as test_sections makes them.
inline json face_config(const scratch_dir& dir, const std::vector<station_spec>& stations,
                        const std::string& target_id, double rate_hz, const json& api = {},
                        const json& database = {}, const json& site = {}) {
  auto doc = read_json_file(std::filesystem::path(GYRORTS_SOURCE_DIR) /
                            "config/face-300m-two-stations.json");
  test_sections(doc, dir, api, database, site);
  doc["targets"][0]["id"] = target_id;
  const auto shipped = doc["stations"];
  if (stations.size() > shipped.size())
    throw std::runtime_error("the face config has " + std::to_string(shipped.size()) + " stations");
  doc["stations"] = json::array();
  for (std::size_t k = 0; k < stations.size(); ++k) {
    auto st = shipped[k];
    st["id"] = stations[k].id;
    st["instrument"]["port"] = stations[k].geocom_port;
    st["targets"] = json::array({target_id});
    st["rate_hz"] = rate_hz;
    doc["stations"].push_back(st);
  }
  return doc;
}

// `gyrorts serve --config` on the test database; `port` is the port it bound.
class serve_process {
 public:
  serve_process(const scratch_dir& dir, const json& config,
                const std::map<std::string, std::string>& extra_env = {},
                const std::string& url = db_url())
      : config_path_(dir / "service.json") {
    write_json_file(config_path_, config);
    child_ = std::make_unique<child>(
        "gyrorts", GYRORTS_E2E_SERVE_BIN,
        std::vector<std::string>{"serve", "--config", config_path_.string(), "--db", url,
                                 "--migrations", (image_root() / "migrations").string()},
        extra_env);
    const std::string marker = "listening on http://";
    while (auto line = child_->read_line(std::chrono::seconds(90))) {
      const auto at = line->find(marker);
      if (at == std::string::npos) continue;
      const auto endpoint = line->substr(at + marker.size(),
                                         line->find(' ', at + marker.size()) - at - marker.size());
      port = static_cast<std::uint16_t>(std::stoi(endpoint.substr(endpoint.rfind(':') + 1)));
      return;
    }
    throw std::runtime_error("gyrorts serve did not start listening (exit status " +
                             std::to_string(child_->stop(SIGKILL)) + ")");
  }
  // SIGTERM: graceful; the exit code (0 expected).
  int stop() { return child_->stop(SIGTERM, std::chrono::seconds(60)); }
  // SIGKILL: no chance to flush anything.
  int kill() { return child_->stop(SIGKILL); }
  bool running() { return child_->running(); }
  pid_t pid() const { return child_->pid(); }

  std::uint16_t port = 0;

 private:
  std::filesystem::path config_path_;
  std::unique_ptr<child> child_;
};

// The stream of `station` for the e2e viewer (token in the query, as a browser sends it).
inline std::string stream_target(const std::string& station,
                                 std::optional<std::int64_t> since = {}) {
  std::string t = "/api/v1/stream?station=" + station + "&access_token=" + viewer_token;
  if (since) t += "&since=" + std::to_string(*since);
  return t;
}

// Waits until the stream holds `n` fixes of `station` after the first `after` of them.
inline bool fixes_flow(ws_stream& ws, const std::string& station, std::size_t after, std::size_t n,
                       std::chrono::seconds timeout) {
  return ws.wait_for([&](const auto& m) { return fixes_of(m, station).size() >= after + n; },
                     timeout);
}

// Waits until the database holds every seq of `station` up to `seq`.
inline bool stored_up_to(const std::string& url, const std::string& station, std::int64_t seq,
                         std::chrono::seconds timeout) {
  return eventually(
      [&] {
        try {
          return db_count(url,
                          "SELECT count(*) FROM fixes WHERE station = $1 AND seq <= " +
                              std::to_string(seq),
                          station) >= seq;
        } catch (const std::exception&) {
          return false;
        }
      },
      timeout, std::chrono::milliseconds(200));
}

// The seqs in `stream` that are strictly increasing; the first violation, if any, as text.
inline std::string check_increasing(const std::vector<std::int64_t>& seqs) {
  for (std::size_t i = 1; i < seqs.size(); ++i)
    if (seqs[i] <= seqs[i - 1])
      return "seq " + std::to_string(seqs[i]) + " after " + std::to_string(seqs[i - 1]);
  return {};
}

// One unlabelled sample of /api/v1/metrics (the first line `NAME VALUE`); -1 when absent.
inline double metric(std::uint16_t port, const std::string& name) {
  std::istringstream in(http_get(port, "/api/v1/metrics", viewer_token).body);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(name + " ", 0) == 0) return std::stod(line.substr(name.size() + 1));
  return -1;
}

// On failure, the station's story as the stream told it.
inline void dump_states(ws_stream& ws) {
  if (!::testing::Test::HasFailure()) return;
  for (const auto& m : ws.messages())
    if (m.value("type", "") == "state")
      std::printf("state %s %s: %s\n", m.value("station", "").c_str(), m.value("state", "").c_str(),
                  m.value("reason", "").c_str());
}

// ISO 8601 UTC with microseconds ("2024-05-01T08:30:00.123456Z") as microseconds since the epoch.
inline std::int64_t iso_to_us(const std::string& t) {
  std::tm tm{};
  int sec = 0;
  if (std::sscanf(t.c_str(), "%d-%d-%dT%d:%d:%d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &sec) != 6)
    throw std::runtime_error("not an ISO time: " + t);
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  tm.tm_sec = sec;
  std::int64_t us = static_cast<std::int64_t>(timegm(&tm)) * 1000000;
  if (const auto dot = t.find('.'); dot != std::string::npos) {
    std::string frac = t.substr(dot + 1, 6);
    while (frac.size() < 6) frac.push_back('0');
    us += std::stoll(frac);
  }
  return us;
}

// What a test of one station needs: its simulator, `gyrorts serve` for it, and its stream read
// from the start.
struct site_options {
  double rate_hz = 20;
  bool static_target = false;
  json api = json::object();
  json database = json::object();
  json site = json::object();   // merged into the config's site block
  json scene = json::object();  // merged into the scene's top level (e.g. time_scale)
  std::map<std::string, std::string> serve_env;
  std::string url = db_url();
};

inline json scene_of(const site_options& o) {
  auto scene = demo_scene(o.rate_hz, o.static_target);
  if (o.scene.is_object()) scene.update(o.scene);
  return scene;
}

class single_site {
 public:
  explicit single_site(site_options o = {})
      : options(std::move(o)),
        station(unique_id("st")),
        target(unique_id("tg")),
        sim(dir, "sim", scene_of(options)),
        config(demo_config(dir, {{station, sim.geocom_port}}, target, options.rate_hz, options.api,
                           options.database, options.site)) {
    start();
  }
  ~single_site() {
    if (ws) dump_states(*ws);
    if (::testing::Test::HasFailure()) dir.keep();
  }
  // (Re)starts the service on the same journal and opens a new stream from the start.
  void start(std::optional<std::string> url = std::nullopt) {
    ws.reset();
    serve =
        std::make_unique<serve_process>(dir, config, options.serve_env, url.value_or(options.url));
    ws = std::make_unique<ws_stream>(serve->port, stream_target(station));
  }
  std::vector<json> fixes() { return fixes_of(ws->messages(), station); }
  bool flowing(std::size_t n, std::chrono::seconds timeout) {
    return fixes_flow(*ws, station, fixes().size(), n, timeout);
  }

  scratch_dir dir;
  site_options options;
  std::string station, target;
  sim_process sim;
  json config;
  std::unique_ptr<serve_process> serve;
  std::unique_ptr<ws_stream> ws;
};

// What a test of the whole face needs: one simulator of the two-station face, `gyrorts serve` with
// both stations (ids of their own, each on its station's GeoCOM port) tracking one target, and a
// stream of each station read from the start. `options.static_target` is not used.
class face_site {
 public:
  explicit face_site(site_options o = {})
      : options(std::move(o)),
        scene(face_scene_of(options)),
        scene_stations(scene_station_ids(scene)),
        target(unique_id("tg")),
        sim(dir, "sim", scene) {
    std::vector<station_spec> specs;
    for (const auto& s : scene_stations) {
      stations.push_back(unique_id("st"));
      specs.push_back({stations.back(), sim.port_of(s)});
    }
    config = face_config(dir, specs, target, options.rate_hz, options.api, options.database,
                         options.site);
    start();
  }
  ~face_site() {
    for (auto& ws : streams)
      if (ws) dump_states(*ws);
    if (::testing::Test::HasFailure()) dir.keep();
  }
  // (Re)starts the service on the same journal and opens a new stream of each station.
  void start(std::optional<std::string> url = std::nullopt) {
    streams.clear();
    serve =
        std::make_unique<serve_process>(dir, config, options.serve_env, url.value_or(options.url));
    for (const auto& id : stations)
      streams.push_back(std::make_unique<ws_stream>(serve->port, stream_target(id)));
  }
  // The fixes station k streamed (k in the scene's order).
  std::vector<json> fixes(std::size_t k) {
    return fixes_of(streams.at(k)->messages(), stations[k]);
  }
  bool flowing(std::size_t k, std::size_t n, std::chrono::seconds timeout) {
    return fixes_flow(*streams.at(k), stations[k], fixes(k).size(), n, timeout);
  }

  scratch_dir dir;
  site_options options;
  json scene;
  std::vector<std::string> scene_stations;  // the scene's ids: "face-1", "face-2"
  std::vector<std::string> stations;        // the service's ids, in the same order
  std::string target;
  sim_process sim;
  json config;
  std::unique_ptr<serve_process> serve;
  std::vector<std::unique_ptr<ws_stream>> streams;

 private:
  static json face_scene_of(const site_options& o) {
    auto s = face_scene(o.rate_hz);
    if (o.scene.is_object()) s.update(o.scene);
    return s;
  }
  static std::vector<std::string> scene_station_ids(const json& scene) {
    std::vector<std::string> ids;
    for (const auto& st : scene.at("stations")) ids.push_back(st.at("id").get<std::string>());
    return ids;
  }
};

// After a graceful stop: every seq 1..max of the station stored exactly once, at least as far as
// the stream went, and each streamed fix stored with the epoch and position it was streamed with.
// `contiguous` false: gaps are checked by the caller (after a SIGKILL, seqs are skipped).
inline void expect_stored_as_streamed(const std::string& url, const std::string& station,
                                      const std::vector<json>& streamed, bool contiguous = true) {
  const auto rows = db_fixes(url, station);
  const auto a = audit(rows);
  if (contiguous) {
    EXPECT_TRUE(a.missing.empty()) << a.missing.size() << " seqs missing in PostgreSQL, first "
                                   << (a.missing.empty() ? 0 : a.missing.front());
  }
  EXPECT_TRUE(a.repeated.empty()) << a.repeated.size() << " seqs stored twice";
  const auto seqs = seqs_of(streamed);
  EXPECT_EQ(check_increasing(seqs), "");
  ASSERT_FALSE(seqs.empty());
  EXPECT_GE(a.max, seqs.back());
  std::map<std::int64_t, const db_fix*> by_seq;
  for (const auto& r : rows) by_seq[r.seq] = &r;
  std::size_t differ = 0;
  for (const auto& f : streamed) {
    const auto it = by_seq.find(f["seq"].get<std::int64_t>());
    if (it == by_seq.end() || it->second->measured_us != iso_to_us(f["t"]) ||
        it->second->northing != f["northing"].get<double>())
      ++differ;
  }
  EXPECT_EQ(differ, 0u) << "streamed fixes not stored as streamed";
}

// The median 3D distance of the stored fixes with seq > `after` from the simulator's truth at
// their distance epoch (joined through the served slope distance), and how many were joined.
// `sim_station`: join only the truth log's lines of that scene station (its id in the scene), for
// a simulator of several stations.
inline std::pair<double, std::size_t> median_error(const std::filesystem::path& truth_log,
                                                   const std::vector<db_fix>& rows,
                                                   std::int64_t after,
                                                   const std::string& sim_station = "") {
  std::map<long long, std::array<double, 3>> served;
  std::ifstream in(truth_log);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("kind", "") != "observation" || !j.contains("served") ||
        !j["served"]["slope"].is_number() || !j.contains("true_at_distance") ||
        !j["true_at_distance"].is_object())
      continue;
    if (!sim_station.empty() && j.value("station", "") != sim_station) continue;
    const auto& t = j["true_at_distance"];
    served[std::llround(j["served"]["slope"].get<double>() * 1e4)] = {
        t["northing"].get<double>(), t["easting"].get<double>(), t["height"].get<double>()};
  }
  std::vector<double> errors;
  for (const auto& r : rows) {
    if (r.seq <= after) continue;
    const auto it = served.find(std::llround(r.slope * 1e4));
    if (it == served.end()) continue;
    const auto& p = it->second;
    errors.push_back(std::sqrt(std::pow(r.northing - p[0], 2) + std::pow(r.easting - p[1], 2) +
                               std::pow(r.height - p[2], 2)));
  }
  if (errors.empty()) return {1e9, 0};
  std::sort(errors.begin(), errors.end());
  return {errors[errors.size() / 2], errors.size()};
}

}  // namespace gyrorts::e2e

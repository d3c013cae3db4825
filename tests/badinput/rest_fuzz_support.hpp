// rest_fuzz_support.hpp: the REST fuzz's world (gyrorts serve on a scratch database with a live
// station on gyrorts-sim) and its judge (who may write, what a PUT must store).
#pragma once

#include "service/config/config.hpp"
#include "tests/badinput/program_run.hpp"
#include "tests/badinput/raw_http.hpp"
#include "tests/badinput/request_generator.hpp"
#include "tests/store/test_support.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include <cstdlib>
#include <deque>
#include <map>

namespace gyrorts::badinput {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

inline const std::string operator_token = "fuzz-operator-secret";
inline const std::string viewer_token = "fuzz-viewer-secret";
inline const std::string station_id = "face-1";

inline std::uint64_t env_number(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

// The service, its simulator and database, as one fixture.
class live_service {
 public:
  live_service()
      : dir_(fs::temp_directory_path() / ("gyrorts-badinput-rest-" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    sim_.emplace(
        std::vector<std::string>{GYRORTS_SIM_PATH, "--scene",
                                 std::string(GYRORTS_SOURCE_DIR) + "/config/scenes/demo-face.json",
                                 "--listen", "127.0.0.1:0", "--control", "127.0.0.1:0"},
        dir_ / "sim");
    const auto ports = sim_->wait_for_line("geocom_port", 30s);
    if (ports.empty()) throw std::runtime_error("gyrorts-sim did not start: " + sim_->err());
    const auto sim_port = json::parse(ports).at("geocom_port").get<int>();

    json config = json::parse(slurp(fs::path(GYRORTS_SOURCE_DIR) / "config/demo-face.json"),
                              nullptr, true, true);
    config["api"]["listen"] = "127.0.0.1:0";
    config["api"]["request_timeout_ms"] = 1000;
    config["api"]["tokens"] =
        json::array({{{"token", operator_token}, {"role", "operator"}, {"name", "fuzz operator"}},
                     {{"token", viewer_token}, {"role", "viewer"}, {"name", "fuzz viewer"}}});
    config["database"]["url"] = db_.url();
    config["database"]["journal_dir"] = (dir_ / "journal").string();
    config["stations"][0]["instrument"]["port"] = sim_port;
    std::ofstream(dir_ / "config.json") << config.dump(2);
    serve_.emplace(
        std::vector<std::string>{GYRORTS_PATH, "serve", "--config", (dir_ / "config.json").string(),
                                 "--migrations", std::string(GYRORTS_SOURCE_DIR) + "/migrations"},
        dir_ / "serve");
    const auto line = serve_->wait_for_line("listening on http://", 60s);
    if (line.empty()) throw std::runtime_error("gyrorts serve did not start: " + serve_->err());
    const auto colon = line.find(':', line.find("http://") + 7);
    port_ = static_cast<std::uint16_t>(std::stoi(line.substr(colon + 1)));
  }
  ~live_service() {
    if (serve_) serve_->stop();
    if (sim_) sim_->stop();
    // On a failure the service's own account is shown (and its directory kept).
    if (::testing::Test::HasFailure() || std::uncaught_exceptions() > 0) {
      const std::string err = serve_ ? serve_->err() : std::string();
      std::cerr << "gyrorts serve's stderr (" << dir_.string() << "):\n"
                << err.substr(err.size() > 20000 ? err.size() - 20000 : 0) << "\n";
      return;
    }
    fs::remove_all(dir_);
  }

  std::uint16_t port() const { return port_; }
  background_program& serve() { return *serve_; }
  background_program& sim() { return *sim_; }

 private:
  fs::path dir_;
  store_test::scratch_db db_;
  std::optional<background_program> sim_;
  std::optional<background_program> serve_;
  std::uint16_t port_ = 0;
};

inline json get_json(raw_http& client, const std::string& target) {
  fuzz_request r;
  r.method = "GET";
  r.target = target;
  r.headers.emplace_back("Authorization", "Bearer " + operator_token);
  const auto a = client.exchange(serialise(r), false);
  if (a.status != 200) throw std::runtime_error(target + " answered " + std::to_string(a.status));
  return json::parse(a.body);
}

// The documented contract of Authorization (docs/api.md): "Bearer TOKEN", the scheme in any case,
// spaces around the token ignored.
inline bool is_operator(const fuzz_request& r) {
  for (const auto& [name, value] : r.headers) {
    if (name != "Authorization") continue;
    if (value.size() < 7) return false;
    std::string scheme = value.substr(0, 7);
    for (auto& c : scheme) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (scheme != "bearer ") return false;
    auto token = value.substr(7);
    while (!token.empty() && token.front() == ' ') token.erase(0, 1);
    while (!token.empty() && token.back() == ' ') token.pop_back();
    return token == operator_token;
  }
  return false;
}

// The deepest nesting of brackets outside strings (a scan, so that it needs no recursion).
inline std::size_t nesting_of(const std::string& text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

// What a PUT of `body` must store, if anything: the validated list (docs/api.md and
// docs/configuration.md: an array or {"<key>": array}, each item valid, ids unique, the station's
// references kept).
inline std::optional<json> accepted_list(const std::string& body, const std::string& key) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return std::nullopt;
  // At most 64 levels (docs/api.md); checked before parsing.
  if (nesting_of(body) > 64) return std::nullopt;
  auto doc = json::parse(body, nullptr, false);
  if (doc.is_discarded()) return std::nullopt;
  if (doc.is_object()) {
    if (doc.size() != 1 || !doc.contains(key)) return std::nullopt;
    doc = json(doc.at(key));
  }
  if (!doc.is_array()) return std::nullopt;
  json stored = json::array();
  try {
    if (key == "control_points") {
      const auto list = service::parse_control_points(doc, "");
      if (std::none_of(list.begin(), list.end(), [](const auto& c) { return c.id == "CP-R1"; }))
        return std::nullopt;
      for (const auto& c : list) stored.push_back(service::to_json(c));
    } else {
      const auto list = service::parse_targets(doc, "");
      if (std::none_of(list.begin(), list.end(), [](const auto& t) { return t.id == "shearer-1"; }))
        return std::nullopt;
      for (const auto& t : list) stored.push_back(service::to_json(t));
    }
  } catch (const service::config_error&) {
    return std::nullopt;
  }
  return stored;
}

inline std::string shown(const std::string& s) {
  std::string out;
  for (const char ch : s.substr(0, 300)) {
    const auto c = static_cast<unsigned char>(ch);
    out += (c >= 32 && c < 127) ? std::string(1, ch) : "\\x" + std::to_string(c);
  }
  return out + (s.size() > 300 ? "...(" + std::to_string(s.size()) + " bytes)" : "");
}

}  // namespace gyrorts::badinput

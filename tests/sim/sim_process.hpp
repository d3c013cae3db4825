// sim_process.hpp: runs gyrorts-sim as a child process on ephemeral ports (it prints them), and
// talks to its control endpoint over HTTP.
#pragma once

#include "tests/support/child_process.hpp"
#include "tests/support/http_client.hpp"

#include <nlohmann/json.hpp>

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace gyrorts::sim::test {

class sim_process {
 public:
  // Starts GYRORTS_SIM_PATH with `args` (add --listen/--control 127.0.0.1:0 yourself) and waits
  // for its start line {"geocom_port":N,"control_port":M,"geocom_ports":{"ID":N,...}}. stderr goes
  // to `stderr_path` ("": nowhere).
  sim_process(const std::vector<std::string>& args, const std::string& stderr_path)
      : child_({.argv = command(args),
                .err = stderr_path.empty() ? gyrorts::test::output::discard()
                                           : gyrorts::test::output::file(stderr_path)}) {
    start_line_ = child_.read_line(std::chrono::seconds(30)).value_or("");
    if (!start_line_.empty()) {
      const auto j = nlohmann::json::parse(start_line_, nullptr, false);
      if (j.is_object()) {
        geocom_port_ = j.value("geocom_port", std::uint16_t{0});
        if (j.contains("control_port") && j["control_port"].is_number()) {
          control_port_ = j["control_port"].get<std::uint16_t>();
        }
        if (j.contains("geocom_ports") && j["geocom_ports"].is_object()) {
          for (const auto& [id, port] : j["geocom_ports"].items()) {
            geocom_ports_[id] = port.get<std::uint16_t>();
          }
        }
      }
    }
  }

  const std::string& start_line() const { return start_line_; }
  std::uint16_t geocom_port() const { return geocom_port_; }
  std::uint16_t control_port() const { return control_port_; }
  // Each station's GeoCOM port by its id (0 when the start line did not give it).
  std::uint16_t geocom_port(const std::string& station) const {
    const auto it = geocom_ports_.find(station);
    return it == geocom_ports_.end() ? 0 : it->second;
  }
  const std::map<std::string, std::uint16_t>& geocom_ports() const { return geocom_ports_; }

  // Sends `signal` and waits for the exit (SIGKILL after 30 s); the exit code (or 128 + signal
  // when killed).
  int stop(int signal = SIGTERM) { return child_.stop(signal); }
  // Waits for the exit by itself (SIGKILL after 30 s); the exit code (or 128 + signal).
  int wait() {
    if (const auto status = child_.wait(std::chrono::seconds(30))) return *status;
    return child_.stop(SIGKILL);
  }

 private:
  static std::vector<std::string> command(const std::vector<std::string>& args) {
    std::vector<std::string> argv{GYRORTS_SIM_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }

  gyrorts::test::child_process child_;  // SIGKILLed and reaped when still running at the end
  std::string start_line_;
  std::uint16_t geocom_port_ = 0;
  std::uint16_t control_port_ = 0;
  std::map<std::string, std::uint16_t> geocom_ports_;
};

struct http_result {
  int status = 0;
  nlohmann::json body;
};

// One HTTP/1.1 request to 127.0.0.1:port (blocking); the body parsed as JSON (discarded when it
// is not).
inline http_result http(std::uint16_t port, const std::string& method, const std::string& target,
                        const std::string& body = "") {
  const auto r = testing::http_call(port, method, target, {}, body);
  return {r.status, nlohmann::json::parse(r.body, nullptr, false)};
}

inline std::vector<nlohmann::json> read_json_lines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  }
  return out;
}

// A fresh directory under the build tree for one test's files.
inline std::string scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(GYRORTS_BINARY_DIR) / "tests" / "sim" / "scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace gyrorts::sim::test

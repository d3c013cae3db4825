// sim_process.hpp: runs gyrorts-sim as a child process on ephemeral ports (it prints them), and
// talks to its control endpoint over HTTP.
#pragma once

#include "tests/support/http_client.hpp"

#include <nlohmann/json.hpp>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gyrorts::sim::test {

class sim_process {
 public:
  // Starts GYRORTS_SIM_PATH with `args` (add --listen/--control 127.0.0.1:0 yourself) and waits
  // for its start line {"geocom_port":N,"control_port":M}. stderr goes to `stderr_path`.
  sim_process(const std::vector<std::string>& args, const std::string& stderr_path) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork");
    if (pid_ == 0) {
      dup2(out[1], 1);
      const std::string err = stderr_path.empty() ? "/dev/null" : stderr_path;
      std::FILE* f = std::fopen(err.c_str(), "w");
      if (f != nullptr) dup2(fileno(f), 2);
      close(out[0]);
      close(out[1]);
      std::vector<std::string> storage = args;
      storage.insert(storage.begin(), GYRORTS_SIM_PATH);
      std::vector<char*> argv;
      for (auto& a : storage) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(out[1]);
    stdout_ = out[0];
    start_line_ = read_line(std::chrono::seconds(30));
    if (!start_line_.empty()) {
      const auto j = nlohmann::json::parse(start_line_, nullptr, false);
      if (j.is_object()) {
        geocom_port_ = j.value("geocom_port", std::uint16_t{0});
        if (j.contains("control_port") && j["control_port"].is_number()) {
          control_port_ = j["control_port"].get<std::uint16_t>();
        }
      }
    }
  }
  sim_process(const sim_process&) = delete;
  sim_process& operator=(const sim_process&) = delete;
  ~sim_process() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (stdout_ >= 0) close(stdout_);
  }

  const std::string& start_line() const { return start_line_; }
  std::uint16_t geocom_port() const { return geocom_port_; }
  std::uint16_t control_port() const { return control_port_; }

  // Sends `signal` and waits for the exit; the exit code (or 128 + signal when killed).
  int stop(int signal = SIGTERM) {
    if (exited_) return status_;
    kill(pid_, signal);
    return wait();
  }
  int wait() {
    int raw = 0;
    waitpid(pid_, &raw, 0);
    exited_ = true;
    status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    return status_;
  }

 private:
  std::string read_line(std::chrono::milliseconds timeout) {
    std::string line;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{stdout_, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char c = 0;
      if (read(stdout_, &c, 1) != 1) break;
      if (c == '\n') return line;
      line.push_back(c);
    }
    return line;
  }

  pid_t pid_ = -1;
  int stdout_ = -1;
  bool exited_ = false;
  int status_ = -1;
  std::string start_line_;
  std::uint16_t geocom_port_ = 0;
  std::uint16_t control_port_ = 0;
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

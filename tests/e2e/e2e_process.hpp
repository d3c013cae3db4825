// e2e_process.hpp: child processes of the end-to-end tests (gyrorts serve, gyrorts-sim), optionally
// started through $GYRORTS_E2E_WRAPPER, and the scratch directory below /tmp they share.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace gyrorts::e2e {

// An environment variable, or "" when unset.
inline std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

// The wrapper every child is started through (the container run), or "".
inline std::string wrapper() {
  return env("GYRORTS_E2E_WRAPPER");
}

// Where the children find repository files: the source tree, or the image's root with a wrapper.
inline std::filesystem::path image_root() {
  const auto root = env("GYRORTS_E2E_IMAGE_ROOT");
  return wrapper().empty() || root.empty() ? std::filesystem::path(GYRORTS_SOURCE_DIR)
                                           : std::filesystem::path(root);
}

// GYRORTS_FAULT_LONG=1: longer outages and more repetitions (scripts/bench).
inline bool fault_long() {
  return env("GYRORTS_FAULT_LONG") == "1";
}

// A fresh directory /tmp/gyrorts-e2e-<pid>-<n>/, removed at the end unless the test failed.
class scratch_dir {
 public:
  scratch_dir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::path("/tmp") /
            ("gyrorts-e2e-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~scratch_dir() {
    if (keep_) return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  scratch_dir(const scratch_dir&) = delete;
  scratch_dir& operator=(const scratch_dir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  void keep() { keep_ = true; }

 private:
  std::filesystem::path path_;
  bool keep_ = false;
};

// A child whose stdout is a pipe read line by line; stderr is inherited (ctest shows it).
class child {
 public:
  // `program` is "gyrorts" or "gyrorts-sim"; `binary` the build's path of it.
  child(const std::string& program, const std::string& binary, std::vector<std::string> args,
        const std::map<std::string, std::string>& extra_env = {}) {
    std::vector<std::string> argv;
    const auto w = wrapper();
    if (!w.empty()) {
      argv = {w, program};
    } else {
      argv = {binary};
    }
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<std::string> envs;
    for (char** e = environ; *e; ++e) {
      const std::string entry = *e;
      if (!extra_env.count(entry.substr(0, entry.find('=')))) envs.push_back(entry);
    }
    for (const auto& [k, v] : extra_env) envs.push_back(k + "=" + v);
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      // The child dies with the test (also when a sanitizer aborts it), so ctest never waits on
      // an orphan holding its output pipe.
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      std::vector<char*> a, e;
      for (auto& s : argv) a.push_back(s.data());
      a.push_back(nullptr);
      for (auto& s : envs) e.push_back(s.data());
      e.push_back(nullptr);
      execve(a[0], a.data(), e.data());
      _exit(127);
    }
    close(out[1]);
    fd_ = out[0];
  }
  child(const child&) = delete;
  child& operator=(const child&) = delete;
  ~child() {
    stop(SIGKILL, std::chrono::seconds(5));
    if (fd_ >= 0) close(fd_);
  }

  pid_t pid() const { return pid_; }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      record(status);
      return false;
    }
    return true;
  }

  // The next line of stdout (without the newline); nothing on timeout or end of file.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
        auto line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[4096];
      const auto n = ::read(fd_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  // Sends `signal`, waits up to `grace` (then SIGKILL); the exit code, or 128 + signal.
  int stop(int signal = SIGTERM, std::chrono::seconds grace = std::chrono::seconds(30)) {
    if (pid_ <= 0) return status_;
    kill(pid_, signal);
    const auto deadline = std::chrono::steady_clock::now() + grace;
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    record(status);
    return status_;
  }
  int exit_status() const { return status_; }

 private:
  void record(int status) {
    pid_ = -1;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  pid_t pid_ = -1;
  int status_ = -1;
  int fd_ = -1;
  std::string buffer_;
};

// Polls `done` every `step` until it holds or `timeout` passes.
template <class F>
bool eventually(F&& done, std::chrono::milliseconds timeout,
                std::chrono::milliseconds step = std::chrono::milliseconds(100)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (done()) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(step);
  }
}

}  // namespace gyrorts::e2e

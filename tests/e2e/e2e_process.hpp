// e2e_process.hpp: child processes of the end-to-end tests (gyrorts serve, gyrorts-sim), optionally
// started through $GYRORTS_E2E_WRAPPER, and the scratch directory below /tmp they share.
#pragma once

#include "tests/support/child_process.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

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

// The command line of `program` ("gyrorts" or "gyrorts-sim"; `binary` the build's path of it):
// through the wrapper when there is one.
inline std::vector<std::string> command_of(const std::string& program, const std::string& binary,
                                           const std::vector<std::string>& args) {
  const auto w = wrapper();
  std::vector<std::string> argv =
      w.empty() ? std::vector<std::string>{binary} : std::vector<std::string>{w, program};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// A child whose stdout is a pipe read line by line; stderr is inherited (ctest shows it).
class child : public test::child_process {
 public:
  child(const std::string& program, const std::string& binary, const std::vector<std::string>& args,
        const std::map<std::string, std::string>& extra_env = {})
      : test::child_process({.argv = command_of(program, binary, args), .env = extra_env}) {}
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

// program_run.hpp: run a program of the project with its stdout and stderr in files under a
// scratch directory, bounded in time, or leave it running in the background (a service, the
// simulator); over tests/support/child_process.hpp.
#pragma once

#include "tests/support/child_process.hpp"

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::badinput {

struct program_result {
  int status = -1;  // exit status, or 128 + signal
  bool timed_out = false;
  bool stopped_ready = false;  // ready_line was seen on stdout and the program was stopped
  std::string out, err;

  // What a sanitizer or the C++ runtime prints when something went wrong inside.
  bool crashed() const {
    return status > 128 || err.find("Sanitizer") != std::string::npos ||
           err.find("runtime error:") != std::string::npos ||
           err.find("terminate called") != std::string::npos;
  }
};

inline std::string slurp(const std::filesystem::path& path) {
  return test::read_file(path);
}

// argv with stdout and stderr in the files `scratch`/stdout and `scratch`/stderr.
inline test::child_options captured(const std::vector<std::string>& argv,
                                    const std::filesystem::path& scratch) {
  std::filesystem::create_directories(scratch);
  return {.argv = argv,
          .out = test::output::file(scratch / "stdout"),
          .err = test::output::file(scratch / "stderr")};
}

// Runs argv with stdout and stderr in files under `scratch`. When `ready` is true the program is
// expected to keep running once it printed a first line on stdout: it is then stopped with SIGTERM
// (its exit status is the one after SIGTERM). Otherwise it must exit by itself within `timeout`.
inline program_result run_program(const std::vector<std::string>& argv,
                                  const std::filesystem::path& scratch, bool ready = false,
                                  std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
  test::child_process child(captured(argv, scratch));
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  program_result r;
  std::optional<int> status;
  if (ready && child.read_line(timeout) && child.running()) {
    child.send_signal(SIGTERM);
    r.stopped_ready = true;
    status = child.wait(std::chrono::seconds(10));
  } else {
    status = child.wait(
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
  }
  r.timed_out = !status;
  r.status = status ? *status : child.stop(SIGKILL);
  r.out = child.out_text();
  r.err = child.err_text();
  return r;
}

// A program left running in the background (a service, the simulator), stdout and stderr in files.
class background_program {
 public:
  background_program(const std::vector<std::string>& argv, const std::filesystem::path& scratch)
      : child_(captured(argv, scratch)) {}

  // The first stdout line containing `text`; empty when the program ended or time ran out.
  std::string wait_for_line(const std::string& text, std::chrono::milliseconds timeout) {
    return child_.wait_for_line(text, timeout).value_or("");
  }

  bool alive() { return child_.running(); }

  // Sends `signal`, waits (SIGKILL after `grace`); the exit status, or 128 + signal.
  int stop(int signal = SIGTERM, std::chrono::seconds grace = std::chrono::seconds(30)) {
    return child_.stop(signal, grace);
  }

  std::string out() const { return child_.out_text(); }
  std::string err() const { return child_.err_text(); }

 private:
  test::child_process child_;  // SIGKILLed and reaped when still running at the end
};

}  // namespace gyrorts::badinput

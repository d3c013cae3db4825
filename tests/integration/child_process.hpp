// child_process.hpp: a program of the project as a child process for the integration tests (stdout
// a pipe, stderr inherited: ctest shows it on failure), over tests/support/child_process.hpp.
#pragma once

#include "tests/support/child_process.hpp"

#include <signal.h>

#include <chrono>
#include <string>
#include <vector>

namespace gyrorts::testing {

class child_process {
 public:
  explicit child_process(std::vector<std::string> argv) : child_({.argv = std::move(argv)}) {}

  pid_t pid() const { return child_.pid(); }

  // The next line the child printed (without the newline); empty at end of file or after a minute.
  std::string read_line() { return child_.read_line(std::chrono::minutes(1)).value_or(""); }

  // Sends `signal` and waits for the exit (SIGKILL after `grace`); the exit status (or 128 +
  // signal).
  int stop(int signal = SIGTERM, std::chrono::seconds grace = std::chrono::seconds(20)) {
    return child_.stop(signal, grace);
  }

 private:
  test::child_process child_;  // SIGKILLed and reaped when still running at the end
};

}  // namespace gyrorts::testing

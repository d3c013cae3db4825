// child_process.hpp: start a program of the project as a child process for integration tests.
#pragma once

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace gyrorts::testing {

// A child whose stdout is a pipe; stderr is inherited (shown by ctest on failure).
class child_process {
 public:
  explicit child_process(std::vector<std::string> argv) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      std::perror("execv");
      _exit(127);
    }
    close(out[1]);
    stdout_ = fdopen(out[0], "r");
  }
  child_process(const child_process&) = delete;
  child_process& operator=(const child_process&) = delete;
  ~child_process() {
    stop(SIGKILL);
    if (stdout_) std::fclose(stdout_);
  }

  pid_t pid() const { return pid_; }

  // The next line the child printed (without the newline); empty at end of file.
  std::string read_line() {
    std::string line;
    int c;
    while ((c = std::fgetc(stdout_)) != EOF && c != '\n') line.push_back(static_cast<char>(c));
    return line;
  }

  // Sends `signal` and waits for the exit; returns the exit status (or 128 + signal).
  int stop(int signal = SIGTERM, std::chrono::seconds grace = std::chrono::seconds(20)) {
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
    pid_ = -1;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return status_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  FILE* stdout_ = nullptr;
};

}  // namespace gyrorts::testing

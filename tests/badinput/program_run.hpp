// program_run.hpp: run a program of the project with its stdout and stderr captured, bounded in
// time.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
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
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs argv with stdout and stderr in files under `scratch`. When `ready` is true the program is
// expected to keep running once it printed a first line on stdout: it is then stopped with SIGTERM
// (its exit status is the one after SIGTERM). Otherwise it must exit by itself within `timeout`.
inline program_result run_program(const std::vector<std::string>& argv,
                                  const std::filesystem::path& scratch, bool ready = false,
                                  std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
  std::filesystem::create_directories(scratch);
  const auto out_path = scratch / "stdout";
  const auto err_path = scratch / "stderr";
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = open("/dev/null", O_RDONLY);
    if (out < 0 || err < 0 || null < 0) _exit(126);
    dup2(null, STDIN_FILENO);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    std::vector<std::string> copy = argv;
    std::vector<char*> args;
    for (auto& a : copy) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::perror("execv");
    _exit(127);
  }
  program_result r;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  bool exited = false;
  while (!exited) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) {
      exited = true;
      break;
    }
    if (ready && slurp(out_path).find('\n') != std::string::npos) {
      kill(pid, SIGTERM);
      r.stopped_ready = true;
      const auto grace = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (waitpid(pid, &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > grace) {
          kill(pid, SIGKILL);
          waitpid(pid, &status, 0);
          r.timed_out = true;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      exited = true;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  return r;
}

// A program left running in the background (a service, the simulator), stdout and stderr in files.
class background_program {
 public:
  background_program(const std::vector<std::string>& argv, const std::filesystem::path& scratch)
      : out_(scratch / "stdout"), err_(scratch / "stderr") {
    std::filesystem::create_directories(scratch);
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      const int out = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int null = open("/dev/null", O_RDONLY);
      if (out < 0 || err < 0 || null < 0) _exit(126);
      dup2(null, STDIN_FILENO);
      dup2(out, STDOUT_FILENO);
      dup2(err, STDERR_FILENO);
      std::vector<std::string> copy = argv;
      std::vector<char*> args;
      for (auto& a : copy) args.push_back(a.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      std::perror("execv");
      _exit(127);
    }
  }
  background_program(const background_program&) = delete;
  background_program& operator=(const background_program&) = delete;
  ~background_program() { stop(SIGKILL); }

  // The first stdout line containing `text`; empty when the program ended or time ran out.
  std::string wait_for_line(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      std::istringstream lines(slurp(out_));
      for (std::string line; std::getline(lines, line);)
        if (line.find(text) != std::string::npos && !lines.eof()) return line;
      if (!alive()) return {};
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return {};
  }

  bool alive() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return false;
    }
    return true;
  }

  // Sends `signal`, waits (SIGKILL after `grace`); the exit status, or 128 + signal.
  int stop(int signal = SIGTERM, std::chrono::seconds grace = std::chrono::seconds(30)) {
    if (!alive()) return status_;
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

  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }

 private:
  std::filesystem::path out_, err_;
  pid_t pid_ = -1;
  int status_ = -1;
};

}  // namespace gyrorts::badinput

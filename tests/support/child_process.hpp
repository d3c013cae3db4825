// child_process.hpp: the tests' one child process: a program started with arguments and extra
// environment, stdout to a pipe or a file, stderr inherited or to a file; its lines read with a
// bound, signalled, waited for with a bound, and killed and reaped when the object goes.
// Header-only: tests/cli includes it (through tests/badinput/program_run.hpp) without linking a
// library of tests/support.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

extern char** environ;

namespace gyrorts::test {

// The whole of a file; empty when it cannot be read.
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Where a child's stdout or stderr goes.
struct output {
  enum class kind { inherit, file, pipe };
  kind to = kind::inherit;
  std::filesystem::path path;  // to == kind::file: created (or truncated) before the start

  static output inherit() { return {}; }
  static output file(std::filesystem::path p) { return {kind::file, std::move(p)}; }
  static output discard() { return file("/dev/null"); }
  static output pipe() { return {kind::pipe, {}}; }  // stdout only
};

struct child_options {
  std::vector<std::string> argv;  // argv[0]: the program's path (no PATH search)
  // Set over the test's own environment, e.g. LD_PRELOAD or a sanitizer's options.
  std::map<std::string, std::string> env;
  output out = output::pipe();
  output err = output::inherit();
};

namespace detail {

// A file descriptor closed when it goes.
class unique_fd {
 public:
  explicit unique_fd(int fd = -1) : fd_(fd) {}
  unique_fd(const unique_fd&) = delete;
  unique_fd& operator=(const unique_fd&) = delete;
  ~unique_fd() { reset(); }
  int get() const { return fd_; }
  void reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_;
};

inline int open_or_throw(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "open " + path.string());
  return fd;
}

// The test's environment with `extra` set over it, as NAME=VALUE entries.
inline std::vector<std::string> environment_with(const std::map<std::string, std::string>& extra) {
  std::vector<std::string> entries;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    if (extra.count(entry.substr(0, entry.find('='))) == 0) entries.push_back(entry);
  }
  for (const auto& [name, value] : extra) entries.push_back(name + "=" + value);
  return entries;
}

inline std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// The exit code, or 128 + the signal that ended the process (as a shell shows it).
inline int exit_code_of(int wait_status) {
  return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
}

}  // namespace detail

// A running child. It gets SIGKILL when the thread that started it ends (also when a sanitizer
// aborts the test), so start it on the thread that owns the object.
class child_process {
 public:
  explicit child_process(child_options options);
  child_process(const child_process&) = delete;
  child_process& operator=(const child_process&) = delete;
  // SIGKILL and reap when still running: no child outlives its test, failed or not.
  ~child_process() {
    if (running()) kill_and_reap();
  }

  pid_t pid() const { return pid_; }
  // False once the child ended (it is reaped here).
  bool running();

  // The next line of stdout (a pipe or a file), without the newline; the unterminated rest when
  // stdout ended; nothing when it ended with nothing left, or when `timeout` passed.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  // The next line of stdout containing `text` (the lines before it are consumed); nothing when
  // stdout ended or `timeout` passed.
  std::optional<std::string> wait_for_line(std::string_view text,
                                           std::chrono::milliseconds timeout);

  // Sends `signal` unless the child already ended.
  void send_signal(int signal) {
    if (running()) ::kill(pid_, signal);
  }
  // Waits up to `timeout` for the exit; the exit code (or 128 + signal), nothing if it still runs.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // Sends `signal`, waits up to `grace`, then SIGKILL; the exit code (or 128 + signal).
  int stop(int signal = SIGTERM, std::chrono::milliseconds grace = std::chrono::seconds(30));

  // After the exit: the exit code (or 128 + signal); -1 while running, or when the status was lost.
  int exit_status() const { return status_; }
  // After the exit: the signal that ended the child, 0 when it exited by itself.
  int terminating_signal() const {
    return ended_ && raw_status_ >= 0 && WIFSIGNALED(raw_status_) ? WTERMSIG(raw_status_) : 0;
  }

  // What the child wrote so far to a file given as its stdout or stderr ("" otherwise).
  std::string out_text() const { return out_.to == output::kind::file ? read_file(out_.path) : ""; }
  std::string err_text() const { return err_.to == output::kind::file ? read_file(err_.path) : ""; }

 private:
  void read_some(std::chrono::milliseconds timeout);
  void record(int raw_status) {
    ended_ = true;
    raw_status_ = raw_status;
    status_ = raw_status < 0 ? -1 : detail::exit_code_of(raw_status);
  }
  void kill_and_reap() {
    ::kill(pid_, SIGKILL);
    int raw = 0;
    pid_t r = -1;
    while ((r = ::waitpid(pid_, &raw, 0)) < 0 && errno == EINTR) {
    }
    record(r == pid_ ? raw : -1);
  }

  output out_, err_;
  pid_t pid_ = -1;
  bool ended_ = false;
  int raw_status_ = -1;
  int status_ = -1;
  detail::unique_fd stdout_;  // the read end of the pipe, or the stdout file opened for reading
  bool stdout_ended_ = false;
  std::string buffer_;  // read from stdout, not yet returned as a line
};

inline child_process::child_process(child_options options)
    : out_(std::move(options.out)), err_(std::move(options.err)) {
  if (options.argv.empty()) throw std::invalid_argument("child_process: no program");
  if (err_.to == output::kind::pipe)
    throw std::invalid_argument("child_process: stderr goes to the test's stderr or to a file");
  // Everything the child needs is made here: between fork and exec it calls async-signal-safe
  // functions only (tests start children from several threads).
  std::vector<std::string> env = detail::environment_with(options.env);
  const std::vector<char*> argv = detail::c_strings(options.argv);
  const std::vector<char*> envp = detail::c_strings(env);
  const std::string exec_failed = "child_process: cannot execute " + options.argv[0] + "\n";
  const detail::unique_fd in(detail::open_or_throw("/dev/null", O_RDONLY));
  detail::unique_fd out_w, err_w;
  if (out_.to == output::kind::pipe) {
    int ends[2];
    if (::pipe2(ends, O_CLOEXEC) != 0)
      throw std::system_error(errno, std::generic_category(), "pipe2");
    stdout_.reset(ends[0]);
    out_w.reset(ends[1]);
  } else if (out_.to == output::kind::file) {
    out_w.reset(detail::open_or_throw(out_.path, O_WRONLY | O_CREAT | O_TRUNC));
    stdout_.reset(detail::open_or_throw(out_.path, O_RDONLY));
  }
  if (err_.to == output::kind::file)
    err_w.reset(detail::open_or_throw(err_.path, O_WRONLY | O_CREAT | O_TRUNC));
  sigset_t no_signals;
  sigemptyset(&no_signals);
  const pid_t parent = ::getpid();

  pid_ = ::fork();
  if (pid_ < 0) throw std::system_error(errno, std::generic_category(), "fork");
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);  // the test went before prctl took effect
    ::sigprocmask(SIG_SETMASK, &no_signals, nullptr);
    // dup2 clears close-on-exec on the copies; the originals close at exec.
    if (::dup2(in.get(), STDIN_FILENO) < 0) ::_exit(126);
    if (out_w.get() >= 0 && ::dup2(out_w.get(), STDOUT_FILENO) < 0) ::_exit(126);
    if (err_w.get() >= 0 && ::dup2(err_w.get(), STDERR_FILENO) < 0) ::_exit(126);
    ::execve(argv[0], argv.data(), envp.data());
    [[maybe_unused]] const auto written =
        ::write(STDERR_FILENO, exec_failed.data(), exec_failed.size());
    ::_exit(127);
  }
}

inline bool child_process::running() {
  if (ended_ || pid_ <= 0) return false;
  int raw = 0;
  const pid_t r = ::waitpid(pid_, &raw, WNOHANG);
  if (r == 0) return true;
  // -1 (ECHILD): reaped elsewhere, its status is lost.
  record(r == pid_ ? raw : -1);
  return false;
}

inline void child_process::read_some(std::chrono::milliseconds timeout) {
  char chunk[4096];
  if (out_.to == output::kind::pipe) {
    pollfd p{stdout_.get(), POLLIN, 0};
    const auto wait_ms = std::min<std::chrono::milliseconds::rep>(timeout.count(), 1000);
    if (::poll(&p, 1, static_cast<int>(wait_ms)) <= 0) return;  // timeout or EINTR
    const auto n = ::read(stdout_.get(), chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      stdout_ended_ = true;
    }
    return;
  }
  // A file: what the child appended since, else a short pause. Whether it runs is asked before
  // the read, so that an empty read after its exit means everything was read.
  const bool was_running = running();
  const auto n = ::read(stdout_.get(), chunk, sizeof chunk);
  if (n > 0) {
    buffer_.append(chunk, static_cast<std::size_t>(n));
  } else if (!was_running || n < 0) {
    stdout_ended_ = true;
  } else {
    std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(10)));
  }
}

inline std::optional<std::string> child_process::read_line(std::chrono::milliseconds timeout) {
  if (out_.to == output::kind::inherit)
    throw std::logic_error("child_process: stdout is not captured");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    if (stdout_ended_) {
      if (buffer_.empty()) return std::nullopt;
      return std::exchange(buffer_, std::string());
    }
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    read_some(left);
  }
}

inline std::optional<std::string> child_process::wait_for_line(std::string_view text,
                                                               std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    auto line = read_line(std::max(left, std::chrono::milliseconds(0)));
    if (!line) return std::nullopt;
    if (line->find(text) != std::string::npos) return line;
  }
}

inline std::optional<int> child_process::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

inline int child_process::stop(int signal, std::chrono::milliseconds grace) {
  if (!running()) return status_;
  ::kill(pid_, signal);
  if (const auto status = wait(grace)) return *status;
  kill_and_reap();
  return status_;
}

}  // namespace gyrorts::test

// broker.hpp: the tests' Mosquitto broker on a free loopback port, and mosquitto_sub/_pub around
// it.
#pragma once

#include "tests/support/child_process.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace gyrorts::mqtt_test {

// The path of `name` on $PATH (or in /usr/sbin, where Debian puts the broker).
inline std::string program(const std::string& name) {
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/usr/bin";
  std::istringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const auto candidate = std::filesystem::path(dir) / name;
    if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  throw std::runtime_error(name + " is not installed (Debian: mosquitto, mosquitto-clients)");
}

// A loopback TCP port nobody listens on now.
inline std::uint16_t free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    throw std::runtime_error("no free port");
  ::close(fd);
  return ntohs(a.sin_port);
}

inline bool accepts(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

// `mosquitto -c` with a conf of its own in `dir`: one loopback listener, anonymous clients, and
// with `persistence` its database in `dir` (kept across stop() and start()).
// A server certificate and its key (PEM) for a TLS listener.
struct tls_files {
  std::filesystem::path cert, key;
};

// A self-signed certificate for 127.0.0.1 (its own CA) made by the openssl command line.
inline tls_files self_signed_certificate(const std::filesystem::path& dir,
                                         const std::string& name) {
  std::filesystem::create_directories(dir);
  const tls_files files{dir / (name + ".crt"), dir / (name + ".key")};
  test::child_process tool(test::child_options{
      .argv = {program("openssl"), "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
               files.key.string(), "-out", files.cert.string(), "-days", "2", "-subj",
               "/CN=127.0.0.1", "-addext", "subjectAltName=IP:127.0.0.1"},
      .env = {},
      .out = test::output::file(dir / (name + ".out")),
      .err = test::output::file(dir / (name + ".err"))});
  const auto status = tool.wait(std::chrono::seconds(60));
  if (!status || *status != 0)
    throw std::runtime_error("openssl failed: " + test::read_file(dir / (name + ".err")));
  return files;
}

class broker {
 public:
  // With `tls`, a second listener (tls_port) takes TLS connections with that certificate.
  broker(std::filesystem::path dir, bool persistence = false,
         std::optional<tls_files> tls = std::nullopt)
      : dir_(std::move(dir)), persistence_(persistence), tls_(std::move(tls)) {
    std::filesystem::create_directories(dir_);
    for (int attempt = 0;; ++attempt) {
      port = free_port();
      if (tls_) tls_port = free_port();
      try {
        start();
        return;
      } catch (const std::exception&) {
        if (attempt == 4) throw;
      }
    }
  }

  // (Re)starts on the same port; returns once it accepts connections.
  void start() {
    const auto conf = dir_ / "mosquitto.conf";
    {
      std::ofstream out(conf);
      out << "listener " << port << " 127.0.0.1\nallow_anonymous true\n";
      out << "log_dest file " << (dir_ / "mosquitto.log").string() << "\n";
      out << "log_type all\n";
      // As root the broker would drop to the user "mosquitto", who cannot write here.
      if (const passwd* pw = ::getpwuid(::geteuid())) out << "user " << pw->pw_name << "\n";
      if (persistence_) out << "persistence true\npersistence_location " << dir_.string() << "/\n";
      if (tls_)
        out << "listener " << tls_port << " 127.0.0.1\nallow_anonymous true\ncertfile "
            << tls_->cert.string() << "\nkeyfile " << tls_->key.string() << "\n";
    }
    process_ = std::make_unique<test::child_process>(
        test::child_options{.argv = {program("mosquitto"), "-c", conf.string()},
                            .env = {},
                            .out = test::output::file(dir_ / "mosquitto.out"),
                            .err = test::output::file(dir_ / "mosquitto.err")});
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
    while (!accepts(port) || (tls_ && !accepts(tls_port))) {
      if (!process_->running() || std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error("mosquitto did not start on port " + std::to_string(port) + ": " +
                                 test::read_file(dir_ / "mosquitto.err"));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // SIGTERM: the broker saves its database (with persistence) and ends.
  int stop() { return process_->stop(SIGTERM); }
  int kill() { return process_->stop(SIGKILL); }
  // SIGSTOP / SIGCONT: connections stay open, nothing is answered meanwhile.
  void pause() { process_->send_signal(SIGSTOP); }
  void resume() { process_->send_signal(SIGCONT); }

  std::string url() const { return "mqtt://127.0.0.1:" + std::to_string(port); }
  std::uint16_t port = 0;
  std::uint16_t tls_port = 0;  // with tls only

 private:
  std::filesystem::path dir_;
  bool persistence_;
  std::optional<tls_files> tls_;
  std::unique_ptr<test::child_process> process_;
};

// One line of `mosquitto_sub -v`: the topic, then the payload.
struct received {
  std::string topic;
  std::string payload;
};

// mosquitto_sub on `filter` (QoS 1 unless `args` say otherwise) printing `topic payload` lines to
// a file of its own.
class subscriber {
 public:
  subscriber(const std::filesystem::path& dir, const std::string& name, std::uint16_t port,
             const std::string& filter, std::vector<std::string> args = {})
      : out_(dir / (name + ".txt")), port_(port) {
    std::vector<std::string> argv = {program("mosquitto_sub"),
                                     "-h",
                                     "127.0.0.1",
                                     "-p",
                                     std::to_string(port),
                                     "-t",
                                     filter,
                                     "-v",
                                     "-q",
                                     "1"};
    argv.insert(argv.end(), args.begin(), args.end());
    process_ = std::make_unique<test::child_process>(test::child_options{
        .argv = argv, .env = {}, .out = test::output::file(out_), .err = test::output::inherit()});
  }

  std::vector<received> messages() const {
    std::vector<received> out;
    std::istringstream in(test::read_file(out_));
    std::string line;
    while (std::getline(in, line)) {
      const auto space = line.find(' ');
      if (space == std::string::npos) {
        out.push_back({line, ""});
      } else {
        out.push_back({line.substr(0, space), line.substr(space + 1)});
      }
    }
    return out;
  }
  std::vector<received> on(const std::string& topic) const {
    std::vector<received> out;
    for (auto& m : messages())
      if (m.topic == topic) out.push_back(std::move(m));
    return out;
  }
  // Publishes probes on `probe_topic` (which the filter must match) until one arrives: the
  // subscription is in place from then on.
  bool ready(const std::string& probe_topic,
             std::chrono::seconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      publish(port_, probe_topic, "probe");
      for (int i = 0; i < 10; ++i) {
        if (!on(probe_topic).empty()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    return false;
  }
  bool running() { return process_->running(); }
  int stop() { return process_->stop(SIGTERM); }

  // mosquitto_pub of one message; its exit code.
  static int publish(std::uint16_t port, const std::string& topic, const std::string& payload,
                     bool retain = false) {
    std::vector<std::string> argv = {program("mosquitto_pub"),
                                     "-h",
                                     "127.0.0.1",
                                     "-p",
                                     std::to_string(port),
                                     "-t",
                                     topic,
                                     "-m",
                                     payload,
                                     "-q",
                                     "1"};
    if (retain) argv.push_back("-r");
    test::child_process p({.argv = argv, .env = {}, .out = test::output::discard(), .err = {}});
    return p.wait(std::chrono::seconds(10)).value_or(-1);
  }

 private:
  std::filesystem::path out_;
  std::uint16_t port_;
  std::unique_ptr<test::child_process> process_;
};

// The retained messages under `filter` now, as a late subscriber gets them
// (mosquitto_sub --retained-only; it ends after the retained ones, or after `wait_s`).
// `count` > 0: it ends after that many.
inline std::vector<received> retained(const std::filesystem::path& dir, std::uint16_t port,
                                      const std::string& filter, int wait_s = 3, int count = 0) {
  static int counter = 0;
  const auto out = dir / ("retained-" + std::to_string(counter++) + ".txt");
  std::vector<std::string> argv = {program("mosquitto_sub"),
                                   "-h",
                                   "127.0.0.1",
                                   "-p",
                                   std::to_string(port),
                                   "-t",
                                   filter,
                                   "-v",
                                   "--retained-only",
                                   "-W",
                                   std::to_string(wait_s)};
  if (count > 0) argv.insert(argv.end(), {"-C", std::to_string(count)});
  test::child_process p({.argv = argv, .env = {}, .out = test::output::file(out), .err = {}});
  p.wait(std::chrono::seconds(wait_s + 10));
  std::vector<received> messages;
  std::istringstream in(test::read_file(out));
  std::string line;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    if (space != std::string::npos)
      messages.push_back({line.substr(0, space), line.substr(space + 1)});
  }
  return messages;
}

// The payload retained on `topic`, if any.
inline std::optional<std::string> retained_on(const std::filesystem::path& dir, std::uint16_t port,
                                              const std::string& topic, int wait_s = 3) {
  for (const auto& m : retained(dir, port, topic, wait_s, 1))
    if (m.topic == topic) return m.payload;
  return std::nullopt;
}

}  // namespace gyrorts::mqtt_test

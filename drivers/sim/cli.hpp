// cli.hpp: gyrorts-sim's command line (parsed into options, or a usage error).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace gyrorts::sim {

struct host_port {
  std::string host;
  std::uint16_t port = 0;  // 0: any free port (printed on start)
};

struct cli_options {
  std::string scene;
  std::string replay;  // --replay TRACE: answer from a recorded trace instead of a scene
  host_port listen;    // the first --listen
  std::vector<host_port> listens;  // every --listen, in order (one, or one per station)
  std::optional<host_port> control;
  std::string truth_log;
  std::optional<std::uint64_t> seed;
  bool help = false;     // --help: print usage_text
  bool version = false;  // --version
};

struct cli_error {
  std::string message;
};

// gyrorts-sim --scene FILE --listen HOST:PORT... [--control HOST:PORT] [--truth-log FILE]
// [--seed N], or gyrorts-sim --replay TRACE --listen HOST:PORT; the message of a cli_error is the
// shared parser's wording.
std::variant<cli_options, cli_error> parse_cli(const std::vector<std::string>& args);

// The GeoCOM port of each of a scene's `stations` (ids in order) from the --listen options: one
// per station, or one for all (port P: P, P+1, ...; port 0: a free port each). A cli_error when
// the count does not fit or a port would pass 65535.
std::variant<std::vector<host_port>, cli_error> station_listens(
    const std::vector<host_port>& listens, const std::vector<std::string>& stations);
std::optional<host_port> parse_host_port(const std::string& text);
bool is_loopback(const std::string& host);

extern const char* const usage_text;

}  // namespace gyrorts::sim

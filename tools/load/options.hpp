// options.hpp: gyrorts-load's command line.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace gyrorts::load {

struct load_options {
  std::size_t stations = 1;
  double rate_hz = 20.0;
  std::size_t clients = 1;
  double duration_s = 30.0;
  double warmup_s = 10.0;
  double setup_timeout_s = 300.0;
  double latency_ms = 0.0;
  double sample_interval_s = 10.0;           // RSS series in the report
  std::string scene;                         // base simulator scene
  std::string base_config;                   // base service config
  std::string gyrorts;                       // the gyrorts executable
  std::string pg_script;                     // scripts/pg
  std::string work_dir;                      // config, journal, logs, PostgreSQL
  std::optional<std::string> db;             // use this database instead of a private one
  bool no_db = false;                        // persistence off
  std::optional<std::string> service;        // HOST:PORT of a running service: do not start one
  std::uint16_t sim_port_base = 0;           // fixed GeoCOM ports (with --service)
  std::optional<std::string> write_config;   // write the service config there and exit
  std::optional<std::size_t> replay_memory;  // api.replay_memory
  std::optional<std::size_t> replay_memory_seconds;  // api.replay_memory_seconds
  std::optional<std::size_t> stream_queue;
  int threads = 2;
  std::string json_out;
  bool check = false;    // exit 1 on any drop, gap or closed client
  bool help = false;     // --help: print usage_text
  bool version = false;  // --version
};

// Bad usage, in the shared parser's wording.
struct usage_error {
  std::string message;
};

std::variant<load_options, usage_error> parse_options(const std::vector<std::string>& args);
extern const char* const usage_text;

}  // namespace gyrorts::load

// service_process.hpp: what gyrorts-load does around the service: its config, the private
// PostgreSQL (scripts/pg), the `gyrorts serve` process, HTTP GETs, /proc samples, row counts.
#pragma once

#include <nlohmann/json.hpp>

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::load {

inline constexpr const char* viewer_token = "load-viewer";
inline constexpr const char* operator_token = "load-operator";

struct config_options {
  std::size_t stations = 1;
  double rate_hz = 20.0;
  double latency_ms = 0.0;
  std::vector<std::uint16_t> ports;  // GeoCOM port of each station
  std::string listen;                // HOST:PORT
  std::filesystem::path journal_dir;
  std::optional<std::size_t> replay_memory;  // api.replay_memory; unset: the service default
  std::optional<std::size_t> replay_memory_seconds;  // api.replay_memory_seconds; likewise
  std::optional<std::size_t> stream_queue;           // api.stream_queue; unset: the service default
};

// N stations from the demo config (`base`: config/demo-face.json): each its own control point
// CP-k and target shearer-k at the demo's coordinates, `rate_hz`, automatic mode.
nlohmann::json service_config(const nlohmann::json& base, const config_options& options);
// Reads a JSON file that may hold // comments (the service configs do).
nlohmann::json read_json_with_comments(const std::filesystem::path& path);

// A free TCP port on 127.0.0.1 (bound and released).
std::uint16_t free_port();

struct http_reply {
  int status = 0;  // 0: no answer
  std::string body;
};
http_reply http_get(const std::string& host, std::uint16_t port, const std::string& target,
                    const std::string& token, std::chrono::milliseconds timeout);

// `gyrorts serve`, started with its output in `log`, stopped with SIGTERM.
class serve_process {
 public:
  serve_process(const std::filesystem::path& binary, const std::vector<std::string>& args,
                const std::filesystem::path& log);
  ~serve_process();
  serve_process(const serve_process&) = delete;
  serve_process& operator=(const serve_process&) = delete;
  pid_t pid() const { return pid_; }
  bool running();
  // SIGTERM, then SIGKILL after `grace`; the exit status (128 + signal when killed).
  int stop(std::chrono::seconds grace);

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// One sample of a process: CPU seconds (user + system) and resident memory.
struct proc_sample {
  double cpu_seconds = 0.0;
  std::uint64_t rss_kib = 0;
  std::uint64_t hwm_kib = 0;  // peak RSS so far (VmHWM)
  bool ok = false;
};
proc_sample sample_process(pid_t pid);
// Busy and total jiffies of the whole machine (/proc/stat "cpu" line).
std::pair<std::uint64_t, std::uint64_t> machine_jiffies();

// scripts/pg start DIR (returns the URL) and stop DIR.
std::string pg_start(const std::filesystem::path& script, const std::filesystem::path& dir);
void pg_stop(const std::filesystem::path& script, const std::filesystem::path& dir);

struct stored_station {
  std::string station;
  std::uint64_t rows = 0;
  std::int64_t min_seq = 0, max_seq = 0;
};
// Rows in `fixes` (all stations).
std::uint64_t count_fixes(const std::string& db_url);
// Per station, the rows with seq above `after` (that station's highest seq before the run; none:
// every row): a run's own fixes even in a database that holds earlier runs.
std::vector<stored_station> stored_per_station(
    const std::string& db_url, const std::map<std::string, std::int64_t>& after = {});

}  // namespace gyrorts::load

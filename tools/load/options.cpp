// options.cpp: parsing gyrorts-load's command line (defaults from the build tree).
#include "tools/load/options.hpp"

#include "drivers/cli/options.hpp"

#include <unistd.h>
#include <array>
#include <charconv>
#include <cstdlib>

namespace gyrorts::load {

const char* const usage_text =
    "usage: gyrorts-load [OPTIONS]\n"
    "  [--stations N] [--rate HZ] [--clients M] [--duration S] [--warmup S]\n"
    "  [--latency-ms MS] [--db URL | --no-db] [--service HOST:PORT]\n"
    "  [--sim-port-base P] [--write-config FILE] [--replay-memory N]\n"
    "  [--replay-memory-seconds S] [--stream-queue N] [--threads T] [--setup-timeout S] [--work "
    "DIR]\n"
    "  [--scene FILE] [--base-config FILE] [--gyrorts BIN] [--pg-script FILE]\n"
    "  [--sample-interval S] [--json FILE] [--check] [-h|--help] [--version]\n"
    "Runs N simulated gyro RTSs at HZ each against `gyrorts serve` (started here with a private\n"
    "PostgreSQL unless --service/--db/--no-db), M WebSocket clients, and reports fixes/s,\n"
    "latencies, drops, CPU and RSS as a table and as JSON (docs/performance.md).\n"
    "Exit: 0 done, 1 the run failed (or --check found a drop), 2 bad usage.\n";

namespace {

bool number(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && end && *end == '\0';
}

bool count(const std::string& text, std::size_t& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && end == text.data() + text.size();
}

constexpr std::array<cli::option, 24> known{{
    {"--stations", "N"},
    {"--rate", "HZ"},
    {"--clients", "M"},
    {"--duration", "S"},
    {"--warmup", "S"},
    {"--setup-timeout", "S"},
    {"--sample-interval", "S"},
    {"--latency-ms", "MS"},
    {"--scene", "FILE"},
    {"--base-config", "FILE"},
    {"--gyrorts", "BIN"},
    {"--pg-script", "FILE"},
    {"--work", "DIR"},
    {"--db", "URL"},
    {"--service", "HOST:PORT"},
    {"--sim-port-base", "P"},
    {"--write-config", "FILE"},
    {"--replay-memory", "N"},
    {"--replay-memory-seconds", "S"},
    {"--stream-queue", "N"},
    {"--threads", "T"},
    {"--json", "FILE"},
    {"--no-db", ""},
    {"--check", ""},
}};

}  // namespace

std::variant<load_options, usage_error> parse_options(const std::vector<std::string>& args) {
  load_options o;
  o.scene = GYRORTS_LOAD_SOURCE_DIR "/config/scenes/demo-face.json";
  o.base_config = GYRORTS_LOAD_SOURCE_DIR "/config/demo-face.json";
  o.gyrorts = GYRORTS_LOAD_GYRORTS;
  o.pg_script = GYRORTS_LOAD_SOURCE_DIR "/scripts/pg";
  o.work_dir = "/tmp/gyrorts-load-" + std::to_string(getpid());
  cli::parsed_args parsed;
  try {
    parsed = cli::parse(args, known);
  } catch (const cli::usage_error& e) {
    return usage_error{e.what()};
  }
  o.help = parsed.help;
  o.version = parsed.version;
  if (o.help || o.version) return o;
  for (const auto& [a, v] : parsed.values) {
    if (a == "--no-db") {
      o.no_db = true;
      continue;
    }
    if (a == "--check") {
      o.check = true;
      continue;
    }
    double d = 0;
    std::size_t n = 0;
    const auto positive = [&v = v, &d](double& field) -> bool {
      if (!number(v, d) || !(d > 0)) return false;
      field = d;
      return true;
    };
    bool ok = true;
    if (a == "--stations") {
      ok = count(v, n) && n >= 1 && n <= 5000;
      o.stations = n;
    } else if (a == "--clients") {
      ok = count(v, n) && n <= 2000;
      o.clients = n;
    } else if (a == "--rate") {
      ok = positive(o.rate_hz) && o.rate_hz <= 20.0;
    } else if (a == "--duration") {
      ok = positive(o.duration_s);
    } else if (a == "--warmup") {
      ok = number(v, o.warmup_s) && o.warmup_s >= 0;
    } else if (a == "--setup-timeout") {
      ok = positive(o.setup_timeout_s);
    } else if (a == "--sample-interval") {
      ok = positive(o.sample_interval_s);
    } else if (a == "--latency-ms") {
      ok = count(v, n) && n <= 1000;  // whole ms: the service's instrument.latency_ms
      o.latency_ms = static_cast<double>(n);
    } else if (a == "--scene") {
      o.scene = v;
    } else if (a == "--base-config") {
      o.base_config = v;
    } else if (a == "--gyrorts") {
      o.gyrorts = v;
    } else if (a == "--pg-script") {
      o.pg_script = v;
    } else if (a == "--work") {
      o.work_dir = v;
    } else if (a == "--db") {
      o.db = v;
    } else if (a == "--service") {
      o.service = v;
    } else if (a == "--sim-port-base") {
      ok = count(v, n) && n >= 1 && n <= 65000;
      o.sim_port_base = static_cast<std::uint16_t>(n);
    } else if (a == "--write-config") {
      o.write_config = v;
    } else if (a == "--replay-memory") {
      ok = count(v, n) && n >= 1;
      o.replay_memory = n;
    } else if (a == "--replay-memory-seconds") {
      ok = count(v, n) && n >= 1 && n <= 86400;
      o.replay_memory_seconds = n;
    } else if (a == "--stream-queue") {
      ok = count(v, n) && n >= 1;
      o.stream_queue = n;
    } else if (a == "--threads") {
      ok = count(v, n) && n >= 1 && n <= 64;
      o.threads = static_cast<int>(n);
    } else if (a == "--json") {
      o.json_out = v;
    }
    if (!ok) return usage_error{"option '" + a + "': bad value '" + v + "'"};
  }
  if (o.db && o.no_db) return usage_error{"options '--db' and '--no-db' exclude each other"};
  if (o.sim_port_base != 0 && o.sim_port_base + o.stations > 65535)
    return usage_error{"options '--sim-port-base' + '--stations' exceed port 65535"};
  return o;
}

}  // namespace gyrorts::load

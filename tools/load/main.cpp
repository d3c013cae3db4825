// main.cpp: gyrorts-load: simulators, the service (started here or running), stream clients, one
// measured window, the report (JSON and a table). Exit 0 ok, 1 run failed (or --check failed),
// 2 bad usage.
#include "drivers/cli/options.hpp"
#include "drivers/cli/version.hpp"
#include "tools/load/options.hpp"
#include "tools/load/report.hpp"
#include "tools/load/service_process.hpp"
#include "tools/load/sim_farm.hpp"
#include "tools/load/stream_clients.hpp"

#include <sys/resource.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

using namespace gyrorts::load;
using std::chrono::steady_clock;

namespace {

double seconds_since(steady_clock::time_point t0) {
  return std::chrono::duration<double>(steady_clock::now() - t0).count();
}

// The 1-minute load average (other work on the machine shows here).
double load_average() {
  std::ifstream in("/proc/loadavg");
  double one = 0;
  in >> one;
  return one;
}

double self_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// The sum of a per-station counter in /metrics (`name{station="..."} N`).
double metric_sum(const std::string& text, const std::string& name) {
  double sum = 0;
  std::size_t pos = 0;
  const std::string head = "\n" + name;
  while ((pos = text.find(head, pos)) != std::string::npos) {
    pos += head.size();
    if (pos < text.size() && text[pos] != '{' && text[pos] != ' ') continue;
    const auto eol = text.find('\n', pos);
    const auto sp = text.rfind(' ', eol);
    if (sp != std::string::npos && sp >= pos) sum += std::stod(text.substr(sp + 1, eol - sp - 1));
  }
  return sum;
}

struct endpoint {
  std::string host;
  std::uint16_t port = 0;
};

endpoint split(const std::string& host_port) {
  const auto c = host_port.rfind(':');
  return {host_port.substr(0, c), static_cast<std::uint16_t>(std::stoi(host_port.substr(c + 1)))};
}

// Station states from /api/v1/health: how many are tracking, and the others by state.
std::pair<std::size_t, nlohmann::ordered_json> tracking(const endpoint& at) {
  const auto reply =
      http_get(at.host, at.port, "/api/v1/health", viewer_token, std::chrono::milliseconds(5000));
  nlohmann::ordered_json states = nlohmann::ordered_json::object();
  if (reply.status != 200) return {0, states};
  const auto j = nlohmann::json::parse(reply.body, nullptr, false);
  std::size_t n = 0;
  if (j.is_discarded() || !j.contains("stations")) return {0, states};
  for (const auto& s : j["stations"]) {
    const std::string st = s.value("state", "?");
    if (st == "tracking") ++n;
    states[st] = states.value(st, 0) + 1;
  }
  return {n, states};
}

int run(const load_options& o) {
  std::filesystem::create_directories(o.work_dir);
  const std::filesystem::path work = o.work_dir;
  epoch_index epochs(o.stations);
  farm_options fo{o.stations, o.rate_hz, o.latency_ms, o.scene, o.sim_port_base};
  sim_farm farm(fo, epochs);

  config_options co;
  co.stations = o.stations;
  co.rate_hz = o.rate_hz;
  co.latency_ms = o.latency_ms;
  co.ports = farm.ports();
  co.journal_dir = work / "journal";
  co.replay_memory = o.replay_memory;
  co.replay_memory_seconds = o.replay_memory_seconds;
  co.stream_queue = o.stream_queue;
  endpoint at = o.service ? split(*o.service) : endpoint{"127.0.0.1", free_port()};
  co.listen = at.host + ":" + std::to_string(at.port);
  const auto config = service_config(read_json_with_comments(o.base_config), co);
  const auto config_path =
      o.write_config ? std::filesystem::path(*o.write_config) : work / "service.json";
  std::ofstream(config_path) << config.dump(2) << "\n";
  if (o.write_config && !o.service) {
    std::cerr << "gyrorts-load: wrote " << config_path << "\n";
    return 0;
  }
  farm.start();

  std::string db_url = o.db.value_or("");
  bool own_pg = false;
  std::unique_ptr<serve_process> serve;
  std::map<std::string, std::int64_t> baseline;
  if (!o.service) {
    if (!o.db && !o.no_db) {
      db_url = pg_start(o.pg_script, work / "pg");
      own_pg = true;
    }
    if (!db_url.empty()) {
      try {  // a database that already holds fixes of these stations: check only the new ones
        for (const auto& s : stored_per_station(db_url)) baseline[s.station] = s.max_seq;
      } catch (const std::exception&) {
        // No fixes table yet: serve creates it.
      }
    }
    std::vector<std::string> args{"serve", "--config", config_path.string(), "--threads",
                                  std::to_string(o.threads)};
    if (!db_url.empty()) args.insert(args.end(), {"--db", db_url});
    serve = std::make_unique<serve_process>(o.gyrorts, args, work / "serve.log");
  }
  const auto stop_all = [&] {
    if (serve) serve->stop(std::chrono::seconds(60));
    farm.stop();
    if (own_pg) pg_stop(o.pg_script, work / "pg");
  };
  const auto fail = [&](const std::string& why) {
    std::cerr << "gyrorts-load: " << why << " (service log: " << (work / "serve.log") << ")\n";
    stop_all();
    return 1;
  };

  // The service up, then every station tracking (automatic mode drives the set-ups).
  const auto started = steady_clock::now();
  nlohmann::ordered_json states;
  for (;;) {
    if (serve && !serve->running()) return fail("gyrorts serve exited during start");
    auto [n, st] = tracking(at);
    states = st;
    if (n == o.stations) break;
    if (seconds_since(started) > o.setup_timeout_s)
      return fail("stations not all tracking after the set-up timeout: " + states.dump());
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  const double setup_s = seconds_since(started);
  std::cerr << "gyrorts-load: " << o.stations << " station(s) tracking after " << setup_s << " s\n";

  stream_clients clients(at.host, at.port, viewer_token, o.clients, o.stations, epochs, o.rate_hz);
  clients.start();
  if (!clients.wait_connected(std::chrono::seconds(60)))
    return fail("stream clients not connected");
  std::this_thread::sleep_for(std::chrono::duration<double>(o.warmup_s));

  const pid_t pid = serve ? serve->pid() : -1;
  const auto metrics = [&] {
    return http_get(at.host, at.port, "/api/v1/metrics", viewer_token,
                    std::chrono::milliseconds(10000))
        .body;
  };
  const auto stored = [&]() -> std::int64_t {
    if (db_url.empty()) return -1;
    try {
      return static_cast<std::int64_t>(count_fixes(db_url));
    } catch (const std::exception&) {
      return -1;
    }
  };
  const std::string m0 = metrics();
  const proc_sample p0 = pid > 0 ? sample_process(pid) : proc_sample{};
  const auto j0 = machine_jiffies();
  const double self0 = self_cpu_seconds();
  const std::int64_t c0 = stored();
  const double load0 = load_average();
  const std::uint64_t r0 = clients.fixes_received();
  const auto t0 = steady_clock::now();
  clients.set_measuring(true);

  nlohmann::ordered_json rss_series = nlohmann::ordered_json::array();
  std::uint64_t rss_max = p0.rss_kib;
  double next_sample = 0.0;
  while (seconds_since(t0) < o.duration_s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    if (serve && !serve->running()) return fail("gyrorts serve exited during the run");
    if (pid > 0) {
      const auto s = sample_process(pid);
      rss_max = std::max(rss_max, s.rss_kib);
      if (seconds_since(t0) >= next_sample) {
        rss_series.push_back({std::round(seconds_since(t0)), s.rss_kib});
        next_sample += o.sample_interval_s;
      }
    }
  }
  clients.set_measuring(false);
  const double window = seconds_since(t0);
  const std::uint64_t r1 = clients.fixes_received();
  const std::int64_t c1 = stored();
  const double load1 = load_average();
  const double self1 = self_cpu_seconds();
  const auto j1 = machine_jiffies();
  const proc_sample p1 = pid > 0 ? sample_process(pid) : proc_sample{};
  const std::string m1 = metrics();
  states = tracking(at).second;
  clients.stop();

  // Stop the service (it flushes the store), then check what PostgreSQL holds.
  int serve_exit = 0;
  if (serve) serve_exit = serve->stop(std::chrono::seconds(60));
  nlohmann::ordered_json store = {{"checked", false}};
  if (!db_url.empty() && serve) {
    try {
      std::uint64_t rows = 0, gaps = 0;
      const auto per_station = stored_per_station(db_url, baseline);
      for (const auto& s : per_station) {
        rows += s.rows;
        gaps += static_cast<std::uint64_t>(s.max_seq - s.min_seq + 1) - s.rows;
      }
      store = {
          {"checked", true}, {"stations", per_station.size()}, {"rows", rows}, {"seq_gaps", gaps}};
    } catch (const std::exception& e) {
      store = {{"checked", false}, {"error", e.what()}};
    }
  }
  farm.stop();
  if (own_pg) pg_stop(o.pg_script, work / "pg");

  // The report.
  const auto totals = clients.totals();
  nlohmann::ordered_json r;
  r["run"] = {{"stations", o.stations},
              {"rate_hz", o.rate_hz},
              {"clients", o.clients},
              {"duration_s", o.duration_s},
              {"warmup_s", o.warmup_s},
              {"window_s", window},
              {"setup_s", setup_s},
              {"instrument_latency_ms", o.latency_ms},
              {"persistence", !db_url.empty()},
              {"service_threads", o.threads},
              {"replay_memory", o.replay_memory ? nlohmann::ordered_json(*o.replay_memory)
                                                : nlohmann::ordered_json("default")},
              {"replay_memory_seconds", o.replay_memory_seconds
                                            ? nlohmann::ordered_json(*o.replay_memory_seconds)
                                            : nlohmann::ordered_json("default")},
              {"hardware_threads", std::thread::hardware_concurrency()},
              {"started_service", serve != nullptr},
              {"serve_exit", serve_exit}};
  const double published =
      metric_sum(m1, "gyrorts_fixes_total") - metric_sum(m0, "gyrorts_fixes_total");
  const double received = static_cast<double>(r1 - r0);
  r["throughput"] = {
      {"offered_per_s", static_cast<double>(o.stations) * o.rate_hz},
      {"published_per_s", published / window},
      {"received_per_s", received / window},
      {"received_per_client_per_s",
       o.clients ? received / window / static_cast<double>(o.clients) : 0.0},
      {"stored_per_s", c0 >= 0 && c1 >= 0
                           ? nlohmann::ordered_json(static_cast<double>(c1 - c0) / window)
                           : nlohmann::ordered_json(nullptr)},
      {"sim_measurements", farm.measurements()}};
  const auto internal =
      subtract(parse_prometheus_histogram(m1, "gyrorts_stream_internal_latency_seconds"),
               parse_prometheus_histogram(m0, "gyrorts_stream_internal_latency_seconds"));
  r["latency"] = {{"end_to_end_ms", latency_json(clients.end_to_end())},
                  {"service_internal_ms", bucket_latency_json(internal)},
                  {"epoch_error_ms", latency_json(clients.epoch_error())},
                  {"unmatched", clients.unmatched()},
                  {"measured_fixes", clients.measured_fixes()}};
  r["drops"] = {{"fixes_received_whole_run", totals.fixes},
                {"seq_gaps", totals.gaps},
                {"gap_events", totals.gap_events},
                {"out_of_order", totals.out_of_order},
                {"unparsed", totals.unparsed},
                {"clients_connected", totals.connected},
                {"clients_closed_early", totals.closed_early},
                {"close_reasons", totals.close_reasons},
                {"first_close_after_s", totals.first_close_after_s},
                {"service_dropped_clients",
                 static_cast<std::uint64_t>(metric_sum(m1, "gyrorts_websocket_dropped_total"))}};
  r["store"] = store;
  const double busy = static_cast<double>(j1.first - j0.first);
  const double total = static_cast<double>(j1.second - j0.second);
  r["cpu"] = {{"service_percent_of_core",
               pid > 0 ? 100.0 * (p1.cpu_seconds - p0.cpu_seconds) / window : 0.0},
              {"machine_busy_percent", total > 0 ? 100.0 * busy / total : 0.0},
              {"load_tool_percent_of_core", 100.0 * (self1 - self0) / window},
              {"load_average_start", load0},
              {"load_average_end", load1}};
  const auto mib = [](std::uint64_t kib) {
    return static_cast<double>(kib) / 1024.0;
  };
  r["memory"] = {{"rss_start_mib", mib(p0.rss_kib)},
                 {"rss_end_mib", mib(p1.rss_kib)},
                 {"rss_max_in_window_mib", mib(rss_max)},
                 {"peak_rss_mib", mib(p1.hwm_kib)},
                 {"rss_growth_percent", p0.rss_kib > 0 ? 100.0 *
                                                             (static_cast<double>(p1.rss_kib) -
                                                              static_cast<double>(p0.rss_kib)) /
                                                             static_cast<double>(p0.rss_kib)
                                                       : 0.0},
                 {"rss_series_kib", rss_series}};
  r["states_at_end"] = states;

  std::cout << report_table(r);
  const std::string text = r.dump(2) + "\n";
  if (!o.json_out.empty()) {
    std::ofstream(o.json_out) << text;
  } else {
    std::cout << text;
  }
  if (o.check) {
    const bool bad = totals.gaps > 0 || totals.out_of_order > 0 || totals.closed_early > 0 ||
                     received <= 0 || (store.value("checked", false) && store["seq_gaps"] != 0);
    if (bad) {
      std::cerr << "gyrorts-load: --check failed (drops, gaps or no fixes)\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto parsed = parse_options(std::vector<std::string>(argv + 1, argv + argc));
  if (const auto* e = std::get_if<usage_error>(&parsed))
    return gyrorts::cli::report_usage_error(std::cerr, "gyrorts-load", e->message,
                                            gyrorts::cli::first_line(usage_text));
  const auto& options = std::get<load_options>(parsed);
  if (options.help) {
    std::cout << usage_text;
    return 0;
  }
  if (options.version) {
    std::cout << gyrorts::build::version_line("gyrorts-load") << "\n";
    return 0;
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << "gyrorts-load: " << e.what() << "\n";
    return 1;
  }
}

// store_bench.cpp: fixes/s into PostgreSQL through the fix writer (COPY via a staging table),
// against one INSERT per fix (autocommit, and batched in transactions), and into the journal alone.
// Usage: store_bench [--db URL] [--rows N] [--insert-rows N]
//   URL defaults to $GYRORTS_BENCH_DB_URL, then $GYRORTS_TEST_DB_URL, else a private cluster is
//   started with scripts/pg in a temporary directory. A scratch database is created and dropped.
#include "service/store/fix_writer.hpp"
#include "service/store/migrations.hpp"
#include "service/store/pg_util.hpp"

#include <pqxx/pqxx>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;
namespace store = gyrorts::service::store;
using clock_type = std::chrono::steady_clock;

gyrorts::service::fix bench_fix(std::int64_t i) {
  gyrorts::service::fix f;
  f.station = "st-" + std::to_string(i % 4);
  f.target = "shearer";
  f.setup_id = 1;
  f.seq = i / 4 + 1;
  f.measured_at = std::chrono::system_clock::now();
  f.received_at = f.measured_at + std::chrono::milliseconds(30);
  const double s = static_cast<double>(i);
  f.observation = {0.5 + s * 1e-6, 1.57 + s * 1e-8, 60.0 + s * 1e-4};
  f.position = {3800100.0 + s * 0.001, 500400.0 + s * 0.0003, -510.0 + s * 1e-5};
  for (std::size_t k = 0; k < 9; ++k) f.covariance[k] = k % 4 == 0 ? 4e-6 : 1e-7;
  f.velocity = {0.2, -0.01, 0.0};
  f.smoothed = f.position;
  return f;
}

std::string run(const std::string& cmd) {
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  if (p == nullptr || ::pclose(p) != 0) throw std::runtime_error("failed: " + cmd);
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

std::string with_database(const std::string& url, const std::string& db) {
  const std::size_t slash = url.find('/', url.find("://") + 3);
  return url.substr(0, slash) + "/" + db;
}

// CPU seconds (user + system) of a process, from /proc/PID/stat; of this process, from getrusage.
double process_cpu(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double self_cpu() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  const auto sec = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

// The backend serving the connection with this application_name in database `db`.
int backend_pid(const std::string& url, const std::string& db, const std::string& app) {
  pqxx::connection c(url);
  pqxx::nontransaction tx(c);
  const auto r = tx.exec_params(
      "SELECT pid FROM pg_stat_activity WHERE datname = $1 AND application_name = $2", db, app);
  return r.empty() ? 0 : r[0][0].as<int>();
}

struct rate {
  double wall = 0;        // fixes per second of wall-clock time
  double cpu = 0;         // fixes per CPU second of the backend plus this process
  double server_cpu = 0;  // backend CPU seconds
  double client_cpu = 0;  // this process's CPU seconds
};

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

// Submits n fixes as fast as the queue takes them (never into the journal), then waits until all
// are committed. Returns fixes/s and the mean cost of one submit() in ns.
struct submit_cost {
  double median_ns = 0, p99_ns = 0, max_ns = 0;
};

std::pair<rate, submit_cost> bench_writer(const std::string& url, const std::string& db,
                                          const fs::path& journal, std::int64_t n) {
  store::writer_options o;
  o.db_url = url;
  o.journal_dir = journal;
  o.srid = 4549;
  store::fix_writer w(o);
  std::vector<gyrorts::service::fix> fixes;
  fixes.reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) fixes.push_back(bench_fix(i));
  std::vector<double> submit_ns;
  submit_ns.reserve(static_cast<std::size_t>(n));
  while (!w.stats().db_up) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const int backend = backend_pid(url, db, "gyrorts-writer");
  const double server0 = process_cpu(backend), client0 = self_cpu();
  const auto t0 = clock_type::now();
  for (std::int64_t i = 0; i < n; ++i) {
    if (i % 1000 == 0)
      while (w.stats().queue_depth + 1000 >= o.queue_capacity)
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    const auto s0 = clock_type::now();
    w.submit(std::move(fixes[static_cast<std::size_t>(i)]));
    submit_ns.push_back(seconds_since(s0) * 1e9);
  }
  if (!w.wait_idle(std::chrono::minutes(10))) throw std::runtime_error("writer did not finish");
  const double t = seconds_since(t0);
  rate r;
  r.server_cpu = process_cpu(backend) - server0;
  r.client_cpu = self_cpu() - client0;
  r.wall = static_cast<double>(n) / t;
  r.cpu = static_cast<double>(n) / (r.server_cpu + r.client_cpu);
  const auto st = w.stats();
  if (st.rows_committed != static_cast<std::uint64_t>(n) || st.overflowed != 0)
    throw std::runtime_error("writer committed " + std::to_string(st.rows_committed));
  std::sort(submit_ns.begin(), submit_ns.end());
  const auto at = [&](double q) {
    return submit_ns[static_cast<std::size_t>(q * static_cast<double>(submit_ns.size() - 1))];
  };
  return {r, {at(0.5), at(0.99), submit_ns.back()}};
}

// One INSERT per fix (prepared), each in its own transaction or `per_tx` to a transaction.
rate bench_insert(const std::string& url, std::int64_t n, std::int64_t per_tx,
                  std::int64_t offset) {
  pqxx::connection c(url);
  const int backend = pqxx::nontransaction(c).exec("SELECT pg_backend_pid()")[0][0].as<int>();
  c.prepare("ins",
            "INSERT INTO fixes (station, target, setup_id, seq, measured_at, received_at, hz, v,"
            " slope, northing, easting, height, covariance, velocity, smoothed_northing,"
            " smoothed_easting, smoothed_height, quality, geom) VALUES ($1, $2, $3, $4, " +
                store::micros_to_timestamptz("$5::bigint") + ", " +
                store::micros_to_timestamptz("$6::bigint") +
                ", $7, $8, $9, $10, $11, $12, $13::float8[], $14::float8[], $15, $16, $17, $18,"
                " ST_SetSRID(ST_MakePoint($11, $10, $12), 4549))"
                " ON CONFLICT (station, seq) DO NOTHING");
  const double server0 = process_cpu(backend), client0 = self_cpu();
  const auto t0 = clock_type::now();
  for (std::int64_t done = 0; done < n;) {
    pqxx::work tx(c);
    for (std::int64_t k = 0; k < per_tx && done < n; ++k, ++done) {
      const auto f = bench_fix(offset + done);
      const auto d = [](double v) {
        return store::format_double(v);
      };
      tx.exec_prepared("ins", f.station, f.target, f.setup_id, f.seq,
                       store::to_micros(f.measured_at), store::to_micros(f.received_at),
                       d(f.observation.hz), d(f.observation.v), d(f.observation.slope),
                       d(f.position.northing), d(f.position.easting), d(f.position.height),
                       store::format_double_array(f.covariance),
                       store::format_double_array(f.velocity), d(f.smoothed.northing),
                       d(f.smoothed.easting), d(f.smoothed.height), f.quality);
    }
    tx.commit();
  }
  rate r;
  r.wall = static_cast<double>(n) / seconds_since(t0);
  r.server_cpu = process_cpu(backend) - server0;
  r.client_cpu = self_cpu() - client0;
  r.cpu = static_cast<double>(n) / (r.server_cpu + r.client_cpu);
  return r;
}

double bench_journal(const fs::path& journal, std::int64_t n) {
  store::writer_options o;
  o.journal_dir = journal;  // no database: everything goes to the journal, fsync per batch
  const auto t0 = clock_type::now();
  {
    store::fix_writer w(o);
    for (std::int64_t i = 0; i < n; ++i) {
      if (i % 1000 == 0)
        while (w.stats().queue_depth + 1000 >= o.queue_capacity)
          std::this_thread::sleep_for(std::chrono::microseconds(200));
      w.submit(bench_fix(i));
    }
    w.stop();
  }
  return static_cast<double>(n) / seconds_since(t0);
}

void truncate_fixes(const std::string& url) {
  pqxx::connection c(url);
  pqxx::nontransaction tx(c);
  tx.exec("TRUNCATE fixes");
  tx.exec("CHECKPOINT");
}

}  // namespace

int main(int argc, char** argv) {
  std::string url;
  std::int64_t rows = 200000, insert_rows = 5000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--db") url = argv[i + 1];
    if (a == "--rows") rows = std::stoll(argv[i + 1]);
    if (a == "--insert-rows") insert_rows = std::stoll(argv[i + 1]);
  }
  for (const char* env : {"GYRORTS_BENCH_DB_URL", "GYRORTS_TEST_DB_URL"})
    if (url.empty() && std::getenv(env) != nullptr) url = std::getenv(env);
  const fs::path tmp = fs::temp_directory_path() / ("store-bench-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const std::string pg = std::string(GYRORTS_SOURCE_DIR) + "/scripts/pg";
  const bool own_cluster = url.empty();
  if (own_cluster) url = run("bash " + pg + " start " + (tmp / "pg").string());
  const std::string db = "store_bench_" + std::to_string(::getpid());
  int status = 0;
  try {
    {
      pqxx::connection c(url);
      pqxx::nontransaction(c).exec("CREATE DATABASE " + db);
    }
    const std::string dburl = with_database(url, db);
    store::apply_migrations(dburl, fs::path(GYRORTS_SOURCE_DIR) / "migrations");

    const auto [writer, submit] = bench_writer(dburl, db, tmp / "journal-w", rows);
    truncate_fixes(dburl);
    const rate insert = bench_insert(dburl, insert_rows, 1, 0);
    truncate_fixes(dburl);
    const rate insert_tx = bench_insert(dburl, rows / 4, 500, 0);
    const double journal_rate = bench_journal(tmp / "journal-j", rows);

    std::printf("store ingest, %lld fixes (4 stations), one database on this machine\n",
                static_cast<long long>(rows));
    std::printf("  %-46s %10s %16s %10s %10s\n", "", "fixes/s", "fixes/CPU-s", "server s",
                "client s");
    const auto line = [](const char* what, const rate& r) {
      std::printf("  %-46s %10.0f %16.0f %10.2f %10.2f\n", what, r.wall, r.cpu, r.server_cpu,
                  r.client_cpu);
    };
    line("fix_writer (COPY -> staging -> INSERT SELECT)", writer);
    line(("INSERT per fix, own transaction (" + std::to_string(insert_rows) + ")").c_str(), insert);
    line(("INSERT per fix, 500 per transaction (" + std::to_string(rows / 4) + ")").c_str(),
         insert_tx);
    std::printf("  %-46s %10.0f\n", "journal only (database down), fsync per batch", journal_rate);
    std::printf(
        "  writer / INSERT own tx: %.1fx wall, %.1fx CPU;  writer / INSERT 500 per tx: "
        "%.1fx wall, %.1fx CPU\n",
        writer.wall / insert.wall, writer.cpu / insert.cpu, writer.wall / insert_tx.wall,
        writer.cpu / insert_tx.cpu);
    std::printf("  submit(): median %.0f ns, p99 %.0f ns, max %.0f us per call (producer thread)\n",
                submit.median_ns, submit.p99_ns, submit.max_ns / 1000.0);
  } catch (const std::exception& e) {
    std::cerr << "store_bench: " << e.what() << "\n";
    status = 1;
  }
  try {
    pqxx::connection c(url);
    pqxx::nontransaction(c).exec("DROP DATABASE IF EXISTS " + db + " WITH (FORCE)");
  } catch (...) {  // best effort
  }
  if (own_cluster) std::system(("bash " + pg + " stop " + (tmp / "pg").string()).c_str());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return status;
}

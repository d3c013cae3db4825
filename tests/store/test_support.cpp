// test_support.cpp: scratch databases, the private cluster (scripts/pg), synthetic records.
#include "tests/store/test_support.hpp"

#include "service/store/migrations.hpp"

#include <pqxx/pqxx>

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>

namespace gyrorts::store_test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string test_db_url() {
  const char* url = std::getenv("GYRORTS_TEST_DB_URL");
  if (url == nullptr || *url == '\0')
    throw std::runtime_error(
        "GYRORTS_TEST_DB_URL is not set: these tests need PostgreSQL (run them with scripts/test)");
  return url;
}

std::string with_database(const std::string& url, const std::string& db) {
  const std::size_t scheme = url.find("://");
  const std::size_t slash = url.find('/', scheme == std::string::npos ? 0 : scheme + 3);
  const std::size_t query = url.find('?');
  const std::string base = url.substr(0, slash == std::string::npos ? query : slash);
  return base + "/" + db + (query == std::string::npos ? "" : url.substr(query));
}

std::string query_value(const std::string& url, const std::string& sql) {
  pqxx::connection c(url);
  pqxx::nontransaction tx(c);
  const auto r = tx.exec(sql);
  if (r.empty() || r[0][0].is_null()) return {};
  return r[0][0].as<std::string>();
}

void exec_sql(const std::string& url, const std::string& sql) {
  pqxx::connection c(url);
  pqxx::nontransaction tx(c);
  tx.exec(sql);
}

namespace {

std::string unique_name(const std::string& prefix) {
  static std::atomic<int> counter{0};
  std::random_device rd;
  return prefix + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
         std::to_string(rd() % 100000);
}

}  // namespace

scratch_db::scratch_db(const std::string& server_url)
    : server_url_(server_url), name_(unique_name("store_t_")) {
  exec_sql(server_url_, "CREATE DATABASE " + name_);
  url_ = with_database(server_url_, name_);
}

scratch_db::~scratch_db() {
  try {
    exec_sql(server_url_, "DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
  } catch (...) {  // the server may be gone (a test stopped it); nothing to clean then
  }
}

fs::path migrations_dir() {
  return fs::path(GYRORTS_SOURCE_DIR) / "migrations";
}

void migrate(const std::string& url) {
  service::store::apply_migrations(url, migrations_dir());
}

temp_dir::temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "gyrorts-store-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

temp_dir::~temp_dir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string run(const std::string& command) {
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) throw std::runtime_error("cannot run: " + command);
  std::string out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(p);
  if (status != 0)
    throw std::runtime_error("command failed (" + std::to_string(status) + "): " + command);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::string s;
  std::getline(in, s);
  return s;
}

}  // namespace

private_cluster::private_cluster() {
  const char* script = std::getenv("GYRORTS_PG_SCRIPT");
  script_ = script != nullptr && *script != '\0'
                ? std::string(script)
                : (fs::path(GYRORTS_SOURCE_DIR) / "scripts" / "pg").string();
  std::string tmpl = (fs::temp_directory_path() / "gyrorts-store-pg-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  dir_ = tmpl;
  url_ = run("bash '" + script_ + "' start '" + dir_.string() + "'");
}

void private_cluster::stop() {
  run("bash '" + script_ + "' stop '" + dir_.string() + "'");
}

// scripts/pg start picks a new free port each time; start the cluster again on its old port
// instead (same options as scripts/pg), so that the URL the writer holds stays valid.
void private_cluster::start() {
  const std::string user = read_text(dir_ / "user");
  const std::string port = read_text(dir_ / "port");
  const fs::path data =
      fs::exists(dir_ / "datadir") ? fs::path(read_text(dir_ / "datadir")) : dir_ / "data";
  const fs::path sock = data.parent_path();
  const std::string as_owner = ::geteuid() == 0 ? "runuser -u postgres -- " : "";
  run(as_owner + "/usr/lib/postgresql/15/bin/pg_ctl -D '" + data.string() + "' -l '" +
      (sock / "postgres.log").string() + "' -w -t 60 -o \"-c listen_addresses=127.0.0.1 -p " +
      port + " -k " + sock.string() + " -c fsync=on -c max_connections=300\" start >/dev/null");
}

private_cluster::~private_cluster() {
  try {
    stop();
  } catch (...) {  // already stopped
  }
  std::error_code ec;
  if (fs::exists(dir_ / "datadir")) {
    fs::remove_all(fs::path(read_text(dir_ / "datadir")).parent_path(), ec);
  }
  fs::remove_all(dir_, ec);
}

service::fix make_fix(const std::string& station, std::int64_t seq) {
  const auto t0 = std::chrono::sys_days(std::chrono::year(2023) / 5 / 17) + 8h + 0min + 3s;
  const double s = static_cast<double>(seq);
  service::fix f;
  f.station = station;
  f.target = seq % 2 == 0 ? "shearer" : "support-42";
  f.setup_id = 7 + seq / 1000;
  f.seq = seq;
  f.measured_at = t0 + std::chrono::microseconds(50000 * seq + 123);
  f.received_at = f.measured_at + std::chrono::microseconds(37001);
  f.observation = {0.1 + s * 1e-4, 1.5707963267948966 + s * 3e-7, 48.25 + s * 0.0123};
  f.position = {3800123.4567 + s * 0.0191, 500456.789 - s * 0.0073, -512.345 + s * 1e-4};
  for (std::size_t i = 0; i < 9; ++i)
    f.covariance[i] = (i % 4 == 0 ? 4e-6 : 1e-7) * (1.0 + static_cast<double>(i)) + s * 1e-12;
  f.velocity = {0.2 + s * 1e-5, -0.0125, 1.0 / 3.0};
  f.smoothed = {f.position.northing + 0.0011, f.position.easting - 0.0007,
                f.position.height + 0.0003};
  f.geodetic = {34.3312345678 + s * 1.7e-10, 117.004912345 - s * 7.9e-11, -520.123 + s * 1e-4};
  f.quality =
      seq % 3 == 0 ? service::quality_rc_warning | service::quality_predicted : service::quality_ok;
  return f;
}

service::station_event make_event(const std::string& station, int i) {
  service::station_event e;
  e.type = static_cast<service::station_event::kind>(i % 3);
  e.station = station;
  e.t = std::chrono::sys_days(std::chrono::year(2023) / 5 / 17) + 8h +
        std::chrono::microseconds(1000003LL * i);
  e.from_state = "ready_for_target";
  e.state = i % 2 == 0 ? "searching_target" : "tracking";
  e.reason = "event " + std::to_string(i) + " with a tab\tand a newline\n and a \\ backslash";
  e.role = e.type == service::station_event::kind::command ? "operator" : "";
  return e;
}

service::target_fix make_target_fix(const std::string& target, std::int64_t seq) {
  service::target_fix f;
  f.target = target;
  f.seq = seq;
  f.t = std::chrono::sys_days(std::chrono::year(2023) / 5 / 17) + 8h +
        std::chrono::microseconds(50000 * seq);
  f.position = {3800100.25 + 0.001 * static_cast<double>(seq), 500400.125, -510.5};
  f.geodetic = {34.3215678901234, 117.0123456789012, -485.25};
  for (std::size_t i = 0; i < 9; ++i) f.covariance[i] = i % 4 == 0 ? 4e-6 : 1e-7;
  f.velocity = {0.25, -0.125, 0.0};
  f.stations = seq % 3 == 0 ? std::vector<std::string>{"st-1"}
                            : std::vector<std::string>{"st-1", "st \"2\", with \\ and ,"};
  f.updated_by = seq % 2 == 0 ? "st-1" : "st-2";
  return f;
}

service::setup_record make_setup(const std::string& station, std::int64_t id) {
  service::setup_record s;
  s.id = id;
  s.station = station;
  s.t = std::chrono::sys_days(std::chrono::year(2023) / 5 / 17) + 7h +
        std::chrono::microseconds(999999 * id);
  s.northing = 3800100.25 + static_cast<double>(id);
  s.easting = 500400.125;
  s.height = -510.5;
  s.omega = 1.2345678901234567;
  s.convergence = -0.0123456789;
  s.gyro_constant = 2.4240684055476695e-4;
  for (std::size_t i = 0; i < 16; ++i)
    s.covariance[i] = i % 5 == 0 ? 1e-6 * static_cast<double>(i + 1) : 1e-9;
  s.method = id % 2 == 0 ? "free_station" : "backsight";
  s.residuals_json = R"([{"control_point":"K1","dn":0.0012,"de":-0.0003,"dh":0.0001}])";
  s.sigma0 = id % 2 == 0 ? 0.87 : 1.0;
  s.quality = "ok";
  s.face_json = R"({"advance":{"advance":0.865,"creep":-0.002}})";
  s.control_points_version = id + 2;
  s.gyro_calibration = id % 2 == 0 ? 0 : 40 + id;
  return s;
}

}  // namespace gyrorts::store_test

// LeakSanitizer: libpqxx 6.4 leaks the PGresult of an exec() that finds the connection broken
// (make_result() throws from encoding_id() before it owns the result; libpqxx PR #500, fixed in
// 7.x). The outage test stops the server, so one may be in flight; nothing else is suppressed.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:PQmakeEmptyPGresult\n";
}

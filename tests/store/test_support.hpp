// test_support.hpp: what the store's tests share: a scratch database per test, a private
// PostgreSQL cluster that a test may stop and start, temporary directories, synthetic fixes.
#pragma once

#include "service/fix.hpp"
#include "service/setup_record.hpp"
#include "service/station_event.hpp"
#include "service/target_fix.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

namespace gyrorts::store_test {

// GYRORTS_TEST_DB_URL; throws std::runtime_error when unset (a test without PostgreSQL fails).
std::string test_db_url();
// The same server, another database name.
std::string with_database(const std::string& url, const std::string& db);
// A single value from a query (text), for checks.
std::string query_value(const std::string& url, const std::string& sql);
void exec_sql(const std::string& url, const std::string& sql);

// A new empty database on `server_url`'s server, dropped (WITH FORCE) by the destructor.
class scratch_db {
 public:
  explicit scratch_db(const std::string& server_url = test_db_url());
  ~scratch_db();
  scratch_db(const scratch_db&) = delete;
  scratch_db& operator=(const scratch_db&) = delete;
  const std::string& url() const { return url_; }

 private:
  std::string server_url_, name_, url_;
};

// The repository's migrations, applied to `url`.
std::filesystem::path migrations_dir();
void migrate(const std::string& url);

class temp_dir {
 public:
  temp_dir();
  ~temp_dir();
  temp_dir(const temp_dir&) = delete;
  temp_dir& operator=(const temp_dir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A PostgreSQL cluster of its own in a temporary directory, started by scripts/pg
// ($GYRORTS_PG_SCRIPT, else the source tree's). stop() and start() keep its port, so a client's URL
// stays valid across an outage. The destructor stops it and removes its files.
class private_cluster {
 public:
  private_cluster();
  ~private_cluster();
  private_cluster(const private_cluster&) = delete;
  private_cluster& operator=(const private_cluster&) = delete;
  const std::string& url() const { return url_; }
  void stop();
  void start();

 private:
  std::filesystem::path dir_;
  std::string script_, url_;
};

// Runs a shell command, returns its standard output; throws when it exits non-zero.
std::string run(const std::string& command);

// A synthetic fix of `station` with seq `seq`: every field a distinct value derived from seq,
// times on whole microseconds.
service::fix make_fix(const std::string& station, std::int64_t seq);
service::station_event make_event(const std::string& station, int i);
// A fused track's fix with values derived from (target, seq); stations "st-1" and "st-2".
service::target_fix make_target_fix(const std::string& target, std::int64_t seq);
service::setup_record make_setup(const std::string& station, std::int64_t id);

}  // namespace gyrorts::store_test

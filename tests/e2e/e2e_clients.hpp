// e2e_clients.hpp: what the end-to-end tests observe with: HTTP with timeouts, a WebSocket stream
// reader on its own thread, and the rows PostgreSQL holds (libpqxx directly). Compiled once in
// e2e_clients.cpp, so that each test file does not instantiate Beast and libpqxx again.
#pragma once

#include "tests/support/http_client.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gyrorts::e2e {

using json = nlohmann::json;

using reply = testing::http_reply;
using testing::http_call;
using testing::http_get;
using testing::http_post;

// A WebSocket client reading every message into memory on its own thread. `paused`: it upgrades
// and then does not read until resume() (a slow client; use a small `receive_buffer`).
struct ws_options {
  std::string bearer;
  int receive_buffer = 0;
  bool paused = false;
};

class ws_stream {
 public:
  ws_stream(std::uint16_t port, const std::string& target, const ws_options& o = ws_options());
  ~ws_stream();
  ws_stream(const ws_stream&) = delete;
  ws_stream& operator=(const ws_stream&) = delete;

  unsigned handshake_status() const;
  bool upgraded() const;
  void resume();
  std::vector<json> messages();
  bool closed();
  // The close code of a close frame received (0: none; the connection may have been cut).
  int close_code();
  bool wait_for(const std::function<bool(const std::vector<json>&)>& done,
                std::chrono::milliseconds timeout);
  bool wait_closed(std::chrono::milliseconds timeout);

 private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

// The fix messages of `station` in a message list, in arrival order.
std::vector<json> fixes_of(const std::vector<json>& messages, const std::string& station);
std::vector<std::int64_t> seqs_of(const std::vector<json>& fixes);
// The state messages of `station`: the states in order.
std::vector<std::string> states_of(const std::vector<json>& messages, const std::string& station);

// A stored fix, as PostgreSQL holds it.
struct db_fix {
  std::int64_t seq = 0;
  std::int64_t measured_us = 0;  // microseconds since the epoch
  std::int64_t setup_id = 0;
  double northing = 0, easting = 0, height = 0;
  double slope = 0;  // the served slope distance (joins a fix to the simulator's truth log)
};

// Every fix of `station`, by seq.
std::vector<db_fix> db_fixes(const std::string& url, const std::string& station);

// A stored update of a fused track, as PostgreSQL holds it.
struct db_target_fix {
  std::int64_t t_us = 0;  // microseconds since the epoch
  std::string updated_by;
  double northing = 0, easting = 0, height = 0;
  double sigma_h = 0;  // m, sqrt(C_nn + C_ee)
  std::size_t stations = 0;
};

// Every update of `target`'s fused track, by epoch.
std::vector<db_target_fix> db_target_track(const std::string& url, const std::string& target);

// One value of a query with the station as $1.
std::int64_t db_count(const std::string& url, const std::string& sql, const std::string& station);

// The seqs in [1, max] that `rows` miss, and those it holds more than once.
struct seq_audit {
  std::int64_t max = 0;
  std::vector<std::int64_t> missing, repeated;
};
seq_audit audit(const std::vector<db_fix>& rows);

}  // namespace gyrorts::e2e

// pg_util.hpp: small helpers shared by the store's PostgreSQL code: connection strings with
// timeouts, exact number and time formatting, the store's error type.
#pragma once

#include "service/store/store_error.hpp"

#include <pqxx/pqxx>

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gyrorts::service::store {

using time_point = std::chrono::system_clock::time_point;

// The advisory lock key under which migrations and the SRID change run ("gyrts" + 1).
inline constexpr std::int64_t schema_lock_key = 0x6779727473000001;

// Adds connect_timeout, TCP keepalives, tcp_user_timeout and application_name to a URL
// (postgresql://...) or key=value connection string, unless it sets them already.
std::string connection_string(const std::string& url, std::string_view application_name);

// Opens a connection; any failure to connect becomes db_unavailable.
std::unique_ptr<pqxx::connection> connect(const std::string& url,
                                          std::string_view application_name);

// True when an idle connection has something to read: the server closed it or sent a FATAL error
// (shutdown, pg_terminate_backend). Checking this before using a connection discards it cleanly;
// letting libpqxx 6.4 discover it in exec() leaks the PGresult (libpqxx PR #500, fixed in 7.x).
bool connection_dropped(pqxx::connection& c);

// Timestamps are stored with microsecond resolution (floored): these convert exactly.
std::int64_t to_micros(time_point t);
time_point from_micros(std::int64_t us);

// Shortest text that parses back to the same double ("NaN", "Infinity", "-Infinity" too).
void append_double(std::string& out, double v);
std::string format_double(double v);
double parse_double(std::string_view text);  // throws std::invalid_argument

// PostgreSQL array literal "{a,b,...}" of doubles, and its parse.
template <class Range>
std::string format_double_array(const Range& values) {
  std::string out = "{";
  bool first = true;
  for (const double v : values) {
    if (!first) out.push_back(',');
    first = false;
    append_double(out, v);
  }
  out.push_back('}');
  return out;
}

// SQL expression turning a bigint of microseconds since the epoch into a timestamptz, and back.
std::string micros_to_timestamptz(std::string_view expr);
std::string timestamptz_to_micros(std::string_view expr);

}  // namespace gyrorts::service::store

// pg_util.cpp: connection strings, exact formatting of doubles and times for PostgreSQL.
#include "service/store/pg_util.hpp"

#include <poll.h>

#include <charconv>
#include <cmath>
#include <system_error>

namespace gyrorts::service::store {

namespace {

bool is_url(const std::string& s) {
  return s.starts_with("postgresql://") || s.starts_with("postgres://");
}

bool mentions(const std::string& s, std::string_view key) {
  return s.find(std::string(key) + "=") != std::string::npos;
}

}  // namespace

std::string connection_string(const std::string& url, std::string_view application_name) {
  const std::pair<std::string_view, std::string> params[] = {
      {"connect_timeout", "3"},
      {"keepalives", "1"},
      {"keepalives_idle", "5"},
      {"keepalives_interval", "2"},
      {"keepalives_count", "3"},
      {"tcp_user_timeout", "10000"},
      {"application_name", std::string(application_name)},
  };
  std::string out = url;
  const bool url_form = is_url(url);
  bool has_query = url.find('?') != std::string::npos;
  for (const auto& [key, value] : params) {
    if (mentions(url, key)) continue;
    if (url_form) {
      out += has_query ? "&" : "?";
      has_query = true;
    } else if (!out.empty()) {
      out += " ";
    }
    out += std::string(key) + "=" + value;
  }
  return out;
}

std::unique_ptr<pqxx::connection> connect(const std::string& url,
                                          std::string_view application_name) {
  try {
    return std::make_unique<pqxx::connection>(connection_string(url, application_name));
  } catch (const pqxx::broken_connection& e) {
    throw db_unavailable(std::string("cannot connect to PostgreSQL: ") + e.what());
  }
}

bool connection_dropped(pqxx::connection& c) {
  const int fd = c.sock();
  if (fd < 0) return true;
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 0) != 0;  // data, hang-up or error on a connection that should be silent
}

std::int64_t to_micros(time_point t) {
  return std::chrono::floor<std::chrono::microseconds>(t.time_since_epoch()).count();
}

time_point from_micros(std::int64_t us) {
  return time_point(
      std::chrono::duration_cast<time_point::duration>(std::chrono::microseconds(us)));
}

void append_double(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "NaN";
    return;
  }
  if (std::isinf(v)) {
    out += v > 0 ? "Infinity" : "-Infinity";
    return;
  }
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

std::string format_double(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

double parse_double(std::string_view text) {
  double v = 0.0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc{} || res.ptr != text.data() + text.size())
    throw std::invalid_argument("not a number: '" + std::string(text) + "'");
  return v;
}

std::string micros_to_timestamptz(std::string_view expr) {
  return "(timestamptz 'epoch' + (" + std::string(expr) + ") * interval '1 microsecond')";
}

std::string timestamptz_to_micros(std::string_view expr) {
  return "(extract(epoch from " + std::string(expr) + ") * 1000000)::bigint";
}

}  // namespace gyrorts::service::store

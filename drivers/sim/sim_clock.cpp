// sim_clock.cpp: the time base and ISO 8601 formatting and parsing (UTC, microseconds).
#include "drivers/sim/sim_clock.hpp"

#include <charconv>
#include <cstdio>

namespace gyrorts::sim {
namespace {

using days = std::chrono::days;

bool parse_int(std::string_view text, std::size_t pos, std::size_t width, int& out) {
  if (pos + width > text.size()) return false;
  for (std::size_t i = pos; i < pos + width; ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
  }
  const auto result = std::from_chars(text.data() + pos, text.data() + pos + width, out);
  return result.ec == std::errc{};
}

}  // namespace

time_base::time_base()
    : boot_utc_(std::chrono::time_point_cast<std::chrono::microseconds>(
          std::chrono::system_clock::now())),
      boot_steady_(std::chrono::steady_clock::now()) {}

time_base::time_base(utc_time boot_utc)
    : boot_utc_(boot_utc), boot_steady_(std::chrono::steady_clock::now()) {}

sim_time time_base::now() const {
  return std::chrono::duration_cast<sim_time>(std::chrono::steady_clock::now() - boot_steady_);
}

std::string format_iso8601(utc_time t) {
  const auto day = std::chrono::floor<days>(t);
  const std::chrono::year_month_day ymd{day};
  const auto in_day = t - day;
  const auto h = std::chrono::duration_cast<std::chrono::hours>(in_day);
  const auto m = std::chrono::duration_cast<std::chrono::minutes>(in_day - h);
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(in_day - h - m);
  const auto us = (in_day - h - m - s).count();
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%04d-%02u-%02uT%02d:%02d:%02d.%06lldZ",
                static_cast<int>(ymd.year()), static_cast<unsigned>(ymd.month()),
                static_cast<unsigned>(ymd.day()), static_cast<int>(h.count()),
                static_cast<int>(m.count()), static_cast<int>(s.count()),
                static_cast<long long>(us));
  return buffer;
}

std::optional<utc_time> parse_iso8601(std::string_view text) {
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  if (!parse_int(text, 0, 4, year) || text.size() < 19 || text[4] != '-' ||
      !parse_int(text, 5, 2, month) || text[7] != '-' || !parse_int(text, 8, 2, day) ||
      (text[10] != 'T' && text[10] != 't' && text[10] != ' ') || !parse_int(text, 11, 2, hour) ||
      text[13] != ':' || !parse_int(text, 14, 2, minute) || text[16] != ':' ||
      !parse_int(text, 17, 2, second)) {
    return std::nullopt;
  }
  if (hour > 23 || minute > 59 || second > 60) return std::nullopt;
  const std::chrono::year_month_day ymd{std::chrono::year{year},
                                        std::chrono::month{static_cast<unsigned>(month)},
                                        std::chrono::day{static_cast<unsigned>(day)}};
  if (!ymd.ok()) return std::nullopt;
  std::size_t pos = 19;
  long long micros = 0;
  if (pos < text.size() && (text[pos] == '.' || text[pos] == ',')) {
    ++pos;
    int digits = 0;
    while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
      if (digits < 6) micros = micros * 10 + (text[pos] - '0');
      ++digits;
      ++pos;
    }
    if (digits == 0) return std::nullopt;
    for (int d = digits; d < 6; ++d) micros *= 10;
  }
  long long offset_minutes = 0;
  if (pos < text.size() && (text[pos] == 'Z' || text[pos] == 'z')) {
    ++pos;
  } else if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) {
    int oh = 0, om = 0;
    const bool negative = text[pos] == '-';
    if (!parse_int(text, pos + 1, 2, oh) || pos + 3 >= text.size() || text[pos + 3] != ':' ||
        !parse_int(text, pos + 4, 2, om) || oh > 23 || om > 59) {
      return std::nullopt;
    }
    offset_minutes = (negative ? -1 : 1) * (oh * 60LL + om);
    pos += 6;
  } else {
    return std::nullopt;  // a time without a zone is ambiguous
  }
  if (pos != text.size()) return std::nullopt;
  utc_time t = std::chrono::sys_days{ymd} + std::chrono::hours{hour} +
               std::chrono::minutes{minute} + std::chrono::seconds{second} +
               std::chrono::microseconds{micros};
  return t - std::chrono::minutes{offset_minutes};
}

}  // namespace gyrorts::sim

// fix_json_writer.cpp: the fix frame written into one buffer: integers by std::to_chars, doubles by
// nlohmann::json's own formatting routine (so that every digit is the same as dump()'s), the time
// and the strings by hand.
#include "service/hub/fix_json_writer.hpp"

#include "service/hub/fix_json.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

namespace gyrorts::service {
namespace {

double sigma_of(double variance) {
  return variance > 0.0 ? std::sqrt(variance) : 0.0;
}

// Well-formed UTF-8 (the Unicode standard's table 3-7: no overlong forms, no surrogates, nothing
// above U+10FFFF), which is what nlohmann::json's decoder accepts. Returns the sequence's length at
// text[i], 0 when it is not well formed.
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) {
    return static_cast<unsigned char>(text[k]);
  };
  const unsigned char c = byte(i);
  const std::size_t left = text.size() - i;
  const auto cont = [&](std::size_t k) {
    return (byte(i + k) & 0xC0u) == 0x80u;
  };
  if (c >= 0xC2 && c <= 0xDF) return left >= 2 && cont(1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    if (left < 3 || !cont(1) || !cont(2)) return 0;
    const unsigned char c1 = byte(i + 1);
    if (c == 0xE0 && c1 < 0xA0) return 0;  // overlong
    if (c == 0xED && c1 > 0x9F) return 0;  // surrogate
    return 3;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    if (left < 4 || !cont(1) || !cont(2) || !cont(3)) return 0;
    const unsigned char c1 = byte(i + 1);
    if (c == 0xF0 && c1 < 0x90) return 0;  // overlong
    if (c == 0xF4 && c1 > 0x8F) return 0;  // above U+10FFFF
    return 4;
  }
  return 0;
}

// At most 6 output bytes per input byte ("\u00XX").
constexpr std::size_t max_escaped_per_byte = 6;

// Writes `text` as a JSON string (quotes included) at p; nullptr when it is not valid UTF-8.
char* put_string(char* p, std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  *p++ = '"';
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80) {
      const std::size_t n = utf8_length(text, i);
      if (n == 0) return nullptr;
      std::memcpy(p, text.data() + i, n);
      p += n;
      i += n;
      continue;
    }
    ++i;
    if (c >= 0x20 && c != '"' && c != '\\') {
      *p++ = static_cast<char>(c);
      continue;
    }
    *p++ = '\\';
    switch (c) {
      case '"':
        *p++ = '"';
        break;
      case '\\':
        *p++ = '\\';
        break;
      case 0x08:
        *p++ = 'b';
        break;
      case 0x09:
        *p++ = 't';
        break;
      case 0x0A:
        *p++ = 'n';
        break;
      case 0x0C:
        *p++ = 'f';
        break;
      case 0x0D:
        *p++ = 'r';
        break;
      default:
        *p++ = 'u';
        *p++ = '0';
        *p++ = '0';
        *p++ = hex[c >> 4];
        *p++ = hex[c & 0x0F];
        break;
    }
  }
  *p++ = '"';
  return p;
}

// nlohmann::json's double: null when not finite, else its to_chars (Grisu2; not always the
// shortest form, which is why std::to_chars would differ from it in about one double in a
// thousand).
constexpr std::size_t max_double_chars = 32;  // "-1.2345678901234567e-308" is 24
char* put_double(char* p, double x) {
  if (!std::isfinite(x)) {
    std::memcpy(p, "null", 4);
    return p + 4;
  }
  return nlohmann::detail::to_chars(p, p + max_double_chars, x);
}

constexpr std::size_t max_int_chars = 20;
char* put_int(char* p, std::int64_t x) {
  return std::to_chars(p, p + max_int_chars, x).ptr;
}

template <std::size_t N>
char* put(char* p, const char (&literal)[N]) {
  std::memcpy(p, literal, N - 1);
  return p + (N - 1);
}

char* put_digits(char* p, long long value, int width) {
  for (int k = width - 1; k >= 0; --k) {
    p[k] = static_cast<char>('0' + value % 10);
    value /= 10;
  }
  return p + width;
}

// format_utc's text ("2024-05-01T08:30:00.123456Z", quotes included) without snprintf; a year
// outside 0..9999 (beyond system_clock's range anyway) through format_utc itself.
constexpr std::size_t max_time_chars = 48;
char* put_time(char* p, clock::time_point t) {
  using namespace std::chrono;
  const auto us = duration_cast<microseconds>(t.time_since_epoch());
  const auto day = floor<days>(us);
  const year_month_day ymd{sys_days{day}};
  const int year = static_cast<int>(ymd.year());
  *p++ = '"';
  if (year < 0 || year > 9999) {
    const std::string text = format_utc(t);
    std::memcpy(p, text.data(), text.size());
    p += text.size();
  } else {
    long long rest = (us - day).count();  // 0 .. 86 399 999 999
    const long long sub = rest % 1000000;
    rest /= 1000000;
    p = put_digits(p, year, 4);
    *p++ = '-';
    p = put_digits(p, static_cast<unsigned>(ymd.month()), 2);
    *p++ = '-';
    p = put_digits(p, static_cast<unsigned>(ymd.day()), 2);
    *p++ = 'T';
    p = put_digits(p, rest / 3600, 2);
    *p++ = ':';
    p = put_digits(p, rest / 60 % 60, 2);
    *p++ = ':';
    p = put_digits(p, rest % 60, 2);
    *p++ = '.';
    p = put_digits(p, sub, 6);
    *p++ = 'Z';
  }
  *p++ = '"';
  return p;
}

// The same exception as dump() throws for the string (it names the byte's index in the string).
[[noreturn]] void throw_invalid_utf8(std::string_view text) {
  (void)nlohmann::json(std::string(text)).dump();
  throw nlohmann::json::type_error::create(316, "invalid UTF-8", nullptr);  // not reached
}

// Keys, punctuation and quality names: 420 bytes; numbers: 15 doubles, 2 integers; the time.
constexpr std::size_t fixed_bound =
    512 + 15 * max_double_chars + 2 * max_int_chars + max_time_chars;

char* write_frame(char* p, const fix_frame_values& v, std::string_view station,
                  std::string_view target) {
  // nlohmann::json's objects are std::maps: their keys come out in byte order.
  p = put(p, "{\"easting\":");
  p = put_double(p, v.position[1]);
  p = put(p, ",\"ellipsoidal_height\":");
  p = put_double(p, v.geodetic[2]);
  p = put(p, ",\"height\":");
  p = put_double(p, v.position[2]);
  p = put(p, ",\"latitude\":");
  p = put_double(p, v.geodetic[0]);
  p = put(p, ",\"longitude\":");
  p = put_double(p, v.geodetic[1]);
  p = put(p, ",\"northing\":");
  p = put_double(p, v.position[0]);
  p = put(p, ",\"quality\":[");
  bool first = true;
  const auto flag = [&](std::uint32_t bit, std::string_view name) {
    if ((v.quality & bit) == 0) return;
    if (!first) *p++ = ',';
    first = false;
    *p++ = '"';
    std::memcpy(p, name.data(), name.size());
    p += name.size();
    *p++ = '"';
  };
  flag(quality_rc_warning, "rc_warning");
  flag(quality_kalman_rejected, "kalman_rejected");
  flag(quality_predicted, "predicted");
  flag(quality_stale_setup, "stale_setup");
  p = put(p, "],\"seq\":");
  p = put_int(p, v.seq);
  p = put(p, ",\"setup\":");
  p = put_int(p, v.setup_id);
  // The geodetic sigmas are the grid's (fix_json.cpp says why): each value is written once and its
  // text copied.
  p = put(p, ",\"sigma\":{\"easting\":");
  char* const sigma_e = p;
  p = put_double(p, v.sigma[1]);
  const std::size_t sigma_e_len = static_cast<std::size_t>(p - sigma_e);
  p = put(p, ",\"ellipsoidal_height\":");
  char* const sigma_h = p;
  p = put_double(p, v.sigma[2]);
  const std::size_t sigma_h_len = static_cast<std::size_t>(p - sigma_h);
  p = put(p, ",\"height\":");
  std::memmove(p, sigma_h, sigma_h_len);
  p += sigma_h_len;
  p = put(p, ",\"latitude\":");
  char* const sigma_n = p;
  p = put_double(p, v.sigma[0]);
  const std::size_t sigma_n_len = static_cast<std::size_t>(p - sigma_n);
  p = put(p, ",\"longitude\":");
  std::memmove(p, sigma_e, sigma_e_len);
  p += sigma_e_len;
  p = put(p, ",\"northing\":");
  std::memmove(p, sigma_n, sigma_n_len);
  p += sigma_n_len;
  p = put(p, "},\"station\":");
  p = put_string(p, station);
  if (p == nullptr) throw_invalid_utf8(station);
  p = put(p, ",\"t\":");
  p = put_time(p, v.measured_at);
  p = put(p, ",\"target\":");
  p = put_string(p, target);
  if (p == nullptr) throw_invalid_utf8(target);
  p = put(p, ",\"type\":\"fix\",\"velocity\":{\"easting\":");
  p = put_double(p, v.velocity[1]);
  p = put(p, ",\"height\":");
  p = put_double(p, v.velocity[2]);
  p = put(p, ",\"northing\":");
  p = put_double(p, v.velocity[0]);
  p = put(p, "}}");
  return p;
}

}  // namespace

fix_frame_values frame_values_of(const fix& value) {
  fix_frame_values v;
  v.seq = value.seq;
  v.setup_id = value.setup_id;
  v.measured_at = value.measured_at;
  v.position = {value.position.northing, value.position.easting, value.position.height};
  v.geodetic = {value.geodetic.latitude, value.geodetic.longitude,
                value.geodetic.ellipsoidal_height};
  v.sigma = {sigma_of(value.covariance[0]), sigma_of(value.covariance[4]),
             sigma_of(value.covariance[8])};
  v.velocity = value.velocity;
  v.quality = value.quality;
  return v;
}

std::string fix_json(const fix_frame_values& values, std::string_view station,
                     std::string_view target) {
  const std::size_t bound = fixed_bound + max_escaped_per_byte * (station.size() + target.size());
  constexpr std::size_t stack_size = 2048;
  if (bound <= stack_size) {
    char buffer[stack_size];
    const char* end = write_frame(buffer, values, station, target);
    return std::string(buffer, static_cast<std::size_t>(end - buffer));
  }
  std::vector<char> buffer(bound);
  const char* end = write_frame(buffer.data(), values, station, target);
  return std::string(buffer.data(), static_cast<std::size_t>(end - buffer.data()));
}

std::string fix_json(const fix& value) {
  return fix_json(frame_values_of(value), value.station, value.target);
}

}  // namespace gyrorts::service

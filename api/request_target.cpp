// request_target.cpp: percent-decoding, path segments, and typed query parameters.
#include "api/request_target.hpp"

#include "service/hub/fix_json.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace gyrorts::api {
namespace {

using service::errc;
using service::failure;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF).
bool valid_utf8(std::string_view s) {
  static constexpr std::uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
  for (std::size_t i = 0; i < s.size();) {
    const unsigned c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80           ? 1
                          : (c >> 5) == 0x6  ? 2
                          : (c >> 4) == 0xE  ? 3
                          : (c >> 3) == 0x1E ? 4
                                             : 0;
    if (n == 0 || i + n > s.size()) return false;
    std::uint32_t cp = n == 1 ? c : c & (0x7Fu >> n);
    for (std::size_t k = 1; k < n; ++k) {
      const unsigned cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0u) != 0x80u) return false;
      cp = (cp << 6) | (cc & 0x3Fu);
    }
    if (cp < least[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n;
  }
  return true;
}

std::string quoted(std::string_view key) {
  return "query parameter '" + std::string(key) + "'";
}

}  // namespace

service::result<std::string> percent_decode(std::string_view text, bool plus_is_space) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '%') {
      if (i + 2 >= text.size()) {
        return failure{errc::malformed, "truncated percent escape"};
      }
      const int hi = hex_value(text[i + 1]);
      const int lo = hex_value(text[i + 2]);
      if (hi < 0 || lo < 0) return failure{errc::malformed, "bad percent escape"};
      const char decoded = static_cast<char>(hi * 16 + lo);
      if (decoded == '\0') return failure{errc::malformed, "NUL in the request target"};
      out.push_back(decoded);
      i += 2;
    } else if (c == '+' && plus_is_space) {
      out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  // Ids and filters go on as text (to PostgreSQL, into JSON): a value that is not UTF-8 would
  // fail there instead of here.
  if (!valid_utf8(out)) return failure{errc::malformed, "the request target is not valid UTF-8"};
  return out;
}

std::optional<std::string_view> query_params::get(std::string_view key) const {
  std::optional<std::string_view> found;
  for (const auto& [k, v] : values_) {
    if (k == key) found = v;
  }
  return found;
}

service::result<std::optional<std::int64_t>> query_params::get_int(std::string_view key,
                                                                   std::int64_t min,
                                                                   std::int64_t max) const {
  const auto text = get(key);
  if (!text) return std::optional<std::int64_t>{};
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec == std::errc::result_out_of_range) {
    return failure{errc::invalid_value, quoted(key) + " is out of range"};
  }
  if (ec != std::errc{} || end != text->data() + text->size() || text->empty()) {
    return failure{errc::malformed, quoted(key) + " must be an integer"};
  }
  if (value < min || value > max) {
    return failure{errc::invalid_value, quoted(key) + " must be in [" + std::to_string(min) + ", " +
                                            std::to_string(max) + "]"};
  }
  return std::optional<std::int64_t>{value};
}

service::result<std::optional<double>> query_params::get_double(std::string_view key) const {
  const auto text = get(key);
  if (!text) return std::optional<double>{};
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec == std::errc::result_out_of_range) {
    return failure{errc::invalid_value, quoted(key) + " is out of range"};
  }
  if (ec != std::errc{} || end != text->data() + text->size() || text->empty()) {
    return failure{errc::malformed, quoted(key) + " must be a number"};
  }
  if (!std::isfinite(value)) return failure{errc::invalid_value, quoted(key) + " must be finite"};
  return std::optional<double>{value};
}

service::result<std::optional<std::chrono::system_clock::time_point>> query_params::get_time(
    std::string_view key) const {
  using opt = std::optional<std::chrono::system_clock::time_point>;
  const auto text = get(key);
  if (!text) return opt{};
  const auto t = service::parse_utc(*text);
  if (!t) {
    return failure{errc::malformed,
                   quoted(key) + " must be an ISO 8601 time such as 2024-05-01T08:30:00Z"};
  }
  return opt{*t};
}

service::result<request_target> parse_request_target(std::string_view target) {
  if (target.empty() || target.front() != '/') {
    return failure{errc::malformed, "the request target must be a path"};
  }
  request_target out;
  const auto qpos = target.find('?');
  const std::string_view raw_path = target.substr(0, qpos);
  const std::string_view raw_query =
      qpos == std::string_view::npos ? std::string_view{} : target.substr(qpos + 1);

  auto path = percent_decode(raw_path, false);
  if (!path) return path.error();
  out.path = std::move(*path);
  std::string_view rest = raw_path.substr(1);
  for (;;) {
    const auto slash = rest.find('/');
    auto segment = percent_decode(rest.substr(0, slash), false);
    if (!segment) return segment.error();
    out.segments.push_back(std::move(*segment));
    if (slash == std::string_view::npos) break;
    rest.remove_prefix(slash + 1);
  }

  std::vector<std::pair<std::string, std::string>> params;
  std::string_view q = raw_query;
  while (!q.empty()) {
    const auto amp = q.find('&');
    const std::string_view pair = q.substr(0, amp);
    if (!pair.empty()) {
      const auto eq = pair.find('=');
      auto key = percent_decode(pair.substr(0, eq), true);
      if (!key) return key.error();
      auto value = percent_decode(
          eq == std::string_view::npos ? std::string_view{} : pair.substr(eq + 1), true);
      if (!value) return value.error();
      params.emplace_back(std::move(*key), std::move(*value));
    }
    if (amp == std::string_view::npos) break;
    q.remove_prefix(amp + 1);
  }
  out.query = query_params(std::move(params));
  return out;
}

}  // namespace gyrorts::api

// codec.cpp: GeoCOM message encoding and parsing, value encodings, CRC-16/ARC and the line framer.
#include "drivers/geocom/codec.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace gyrorts::geocom {
namespace {

constexpr std::string_view request_prefix = "%R1Q,";
constexpr std::string_view reply_prefix = "%R1P,";
constexpr std::string_view hex_digits = "0123456789ABCDEF";

boost::system::error_code error(client_errc code) {
  return make_error_code(code);
}

std::string_view trim_line(std::string_view line) {
  while (!line.empty() && (line.front() == '\n' || line.front() == '\r')) line.remove_prefix(1);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  return line;
}

template <class T>
std::optional<T> parse_unsigned(std::string_view digits) {
  if (digits.empty() || digits.size() > 10) return std::nullopt;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  T value{};
  auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc{} || ptr != digits.data() + digits.size()) return std::nullopt;
  return value;
}

// The header of a message, between the prefix and the colon.
struct header {
  std::uint32_t first = 0;  // rpc (request) or rc_com (reply)
  std::optional<std::uint16_t> trid;
  std::string_view body;  // everything after the colon
};

result<header> parse_header(std::string_view line, std::string_view prefix) {
  line = trim_line(line);
  if (line.substr(0, prefix.size()) != prefix) return error(client_errc::not_geocom);
  const std::size_t colon = line.find(':', prefix.size());
  if (colon == std::string_view::npos) return error(client_errc::malformed);
  std::string_view fields = line.substr(prefix.size(), colon - prefix.size());

  std::array<std::string_view, 3> field{};
  std::size_t count = 0;
  std::array<std::size_t, 3> field_start{};
  std::size_t start = 0;
  while (true) {
    if (count == field.size()) return error(client_errc::malformed);
    const std::size_t comma = fields.find(',', start);
    field_start[count] = start;
    field[count++] = fields.substr(start, comma == std::string_view::npos ? comma : comma - start);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }

  header out;
  const auto first = parse_unsigned<std::uint32_t>(field[0]);
  if (!first) return error(client_errc::malformed);
  out.first = *first;
  if (count >= 2) {
    const auto trid = parse_unsigned<std::uint32_t>(field[1]);
    if (!trid || *trid > max_trid) return error(client_errc::malformed);
    out.trid = static_cast<std::uint16_t>(*trid);
  }
  if (count == 3) {
    const auto crc = parse_unsigned<std::uint32_t>(field[2]);
    if (!crc || *crc > 0xFFFFu) return error(client_errc::malformed);
    // The CRC covers the message with ",<crc>" removed.
    const std::size_t crc_at = prefix.size() + field_start[2] - 1;
    std::string covered(line.substr(0, crc_at));
    covered.append(line.substr(colon));
    if (crc16_arc(covered) != *crc) return error(client_errc::crc_mismatch);
  }
  out.body = line.substr(colon + 1);
  return out;
}

std::string encode_message(std::string_view prefix, std::uint32_t first,
                           const std::optional<std::uint16_t>& trid, bool with_trid, bool with_crc,
                           std::string_view body) {
  std::string head(prefix);
  head += std::to_string(first);
  if (trid || with_trid || with_crc) {
    head += ',';
    head += std::to_string(trid.value_or(0));
  }
  std::string out;
  if (with_crc) {
    std::string covered = head;
    covered += ':';
    covered.append(body);
    out = head + ',' + std::to_string(crc16_arc(covered)) + ':';
  } else {
    out = head + ':';
  }
  out.append(body);
  out += "\r\n";
  return out;
}

std::string join(const std::vector<std::string>& params, std::string first = {}) {
  for (const std::string& p : params) {
    if (!first.empty()) first += ',';
    first += p;
  }
  return first;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

std::uint16_t crc16_arc(std::string_view bytes) noexcept {
  std::uint16_t crc = 0;
  for (char ch : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ static_cast<unsigned char>(ch));
    for (int bit = 0; bit < 8; ++bit) {
      const bool lsb = (crc & 1u) != 0;
      crc = static_cast<std::uint16_t>(crc >> 1);
      if (lsb) crc = static_cast<std::uint16_t>(crc ^ 0xA001u);
    }
  }
  return crc;
}

std::string encode_request(const request& message, bool with_crc) {
  return encode_message(request_prefix, message.rpc, message.trid, false, with_crc,
                        join(message.params));
}

std::string encode_reply(const reply& message, bool with_crc) {
  return encode_message(reply_prefix, static_cast<std::uint32_t>(message.rc_com), message.trid,
                        true, with_crc, join(message.params, std::to_string(message.rc)));
}

result<request> parse_request(std::string_view line) {
  auto head = parse_header(line, request_prefix);
  if (!head) return head.error();
  auto params = split_params(head->body);
  if (!params) return params.error();
  return request{head->first, head->trid, std::move(*params)};
}

result<reply> parse_reply(std::string_view line) {
  auto head = parse_header(line, reply_prefix);
  if (!head) return head.error();
  if (head->first > 0xFFFFu) return error(client_errc::malformed);
  auto params = split_params(head->body);
  if (!params) return params.error();
  if (params->empty()) return error(client_errc::malformed);  // the rc is mandatory
  const auto rc = parse_unsigned<std::uint32_t>(params->front());
  if (!rc || *rc > 0xFFFFu) return error(client_errc::malformed);
  reply out;
  out.rc_com = static_cast<int>(head->first);
  out.trid = head->trid;
  out.rc = static_cast<int>(*rc);
  out.params.assign(std::make_move_iterator(params->begin() + 1),
                    std::make_move_iterator(params->end()));
  return out;
}

result<std::vector<std::string>> split_params(std::string_view text) {
  std::vector<std::string> out;
  if (text.empty()) return out;
  std::size_t start = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character cannot end the string
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == ',') {
      if (i == start) return error(client_errc::malformed);
      out.emplace_back(text.substr(start, i - start));
      start = i + 1;
    }
  }
  if (in_string || start >= text.size()) return error(client_errc::malformed);
  out.emplace_back(text.substr(start));
  return out;
}

std::string encode_double(double value) {
  if (!std::isfinite(value))
    throw std::invalid_argument("geocom: cannot encode a non-finite double");
  std::array<char, 400> buffer{};
  auto [ptr, ec] =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::fixed);
  if (ec != std::errc{}) throw std::invalid_argument("geocom: double does not fit the buffer");
  return std::string(buffer.data(), ptr);
}

std::string encode_long(std::int64_t value) {
  return std::to_string(value);
}

std::string encode_bool(bool value) {
  return value ? "1" : "0";
}

std::string encode_string(std::string_view value) {
  std::string out;
  out.reserve(value.size() + 2);
  out += '"';
  for (char c : value) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte < 0x20 || byte == 0x7F) {
      out += "\\x";
      out += hex_digits[byte >> 4];
      out += hex_digits[byte & 0x0F];
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

std::string encode_hex(std::span<const std::uint8_t> bytes) {
  std::string out;
  out.reserve(bytes.size() * 2 + 2);
  out += '\'';
  for (std::uint8_t b : bytes) {
    out += hex_digits[b >> 4];
    out += hex_digits[b & 0x0F];
  }
  out += '\'';
  return out;
}

result<double> decode_double(std::string_view token) {
  if (token.empty()) return error(client_errc::bad_value);
  const char c0 = token.front();
  if (!(c0 == '-' || c0 == '.' || (c0 >= '0' && c0 <= '9'))) return error(client_errc::bad_value);
  double value = 0.0;
  auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc{} || ptr != token.data() + token.size() || !std::isfinite(value)) {
    return error(client_errc::bad_value);
  }
  return value;
}

result<std::int64_t> decode_long(std::string_view token) {
  std::int64_t value = 0;
  if (token.empty()) return error(client_errc::bad_value);
  auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc{} || ptr != token.data() + token.size()) return error(client_errc::bad_value);
  return value;
}

result<bool> decode_bool(std::string_view token) {
  if (token == "0") return false;
  if (token == "1") return true;
  return result<bool>(boost::system::in_place_error, error(client_errc::bad_value));
}

result<std::string> decode_string(std::string_view token) {
  if (token.size() < 2 || token.front() != '"' || token.back() != '"') {
    return error(client_errc::bad_value);
  }
  std::string_view inner = token.substr(1, token.size() - 2);
  std::string out;
  out.reserve(inner.size());
  for (std::size_t i = 0; i < inner.size(); ++i) {
    const char c = inner[i];
    if (c == '"') return error(client_errc::bad_value);
    if (c != '\\') {
      out += c;
      continue;
    }
    if (++i == inner.size()) return error(client_errc::bad_value);
    switch (inner[i]) {
      case '"':
      case '\\':
        out += inner[i];
        break;
      case 'n':
        out += '\n';
        break;
      case 'r':
        out += '\r';
        break;
      case 't':
        out += '\t';
        break;
      case 'x': {
        if (i + 2 >= inner.size()) return error(client_errc::bad_value);
        const int hi = hex_value(inner[i + 1]);
        const int lo = hex_value(inner[i + 2]);
        if (hi < 0 || lo < 0) return error(client_errc::bad_value);
        out += static_cast<char>(hi * 16 + lo);
        i += 2;
        break;
      }
      default:
        return error(client_errc::bad_value);
    }
  }
  return out;
}

result<std::vector<std::uint8_t>> decode_hex(std::string_view token) {
  if (token.size() < 2 || token.front() != '\'' || token.back() != '\'' || token.size() % 2 != 0) {
    return error(client_errc::bad_value);
  }
  std::vector<std::uint8_t> out;
  out.reserve((token.size() - 2) / 2);
  for (std::size_t i = 1; i + 1 < token.size(); i += 2) {
    const int hi = hex_value(token[i]);
    const int lo = hex_value(token[i + 1]);
    if (hi < 0 || lo < 0) return error(client_errc::bad_value);
    out.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
  }
  return out;
}

void line_framer::feed(std::string_view bytes) {
  while (!bytes.empty()) {
    const std::size_t lf = bytes.find('\n');
    const std::string_view piece = lf == std::string_view::npos ? bytes : bytes.substr(0, lf);
    bytes.remove_prefix(lf == std::string_view::npos ? bytes.size() : lf + 1);
    if (!discarding_) {
      if (partial_.size() + piece.size() > max_line_) {
        partial_.clear();
        ready_.emplace_back(error(client_errc::line_too_long));
        discarding_ = true;
      } else {
        partial_.append(piece);
      }
    }
    if (lf != std::string_view::npos) {
      if (!discarding_) finish_line();
      discarding_ = false;
      partial_.clear();
    }
  }
}

void line_framer::finish_line() {
  if (!partial_.empty() && partial_.back() == '\r') partial_.pop_back();
  const std::size_t start = partial_.find("%R1");
  if (start == std::string::npos) return;  // garbage or an empty line
  ready_.emplace_back(partial_.substr(start));
}

std::optional<result<std::string>> line_framer::next() {
  if (ready_.empty()) return std::nullopt;
  result<std::string> out = std::move(ready_.front());
  ready_.pop_front();
  return out;
}

void line_framer::reset() noexcept {
  partial_.clear();
  discarding_ = false;
  ready_.clear();
}

}  // namespace gyrorts::geocom

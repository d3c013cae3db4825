// codec.hpp: the GeoCOM ASCII codec, pure (no I/O): messages, value encodings, CRC and line framer.
#pragma once

#include "drivers/geocom/errc.hpp"
#include "drivers/instrument.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::geocom {

template <class T>
using result = drivers::result<T>;

// Wire format (GeoCOM ASCII protocol):
//   request  %R1Q,<rpc>[,<trid>[,<crc>]]:<p0>,<p1>,...            then CR LF
//   reply    %R1P,<rc_com>[,<trid>[,<crc>]]:<rc>[,<p0>,<p1>,...]  then CR LF
// <crc> is CRC-16/ARC (decimal) of the message with ",<crc>" removed and without the terminator.
// It needs a transaction id in front of it, so encoding with a CRC writes trid 0 when none is set.
// Replies always carry the trid field, as instruments send it (0 when the request had none).
// Parameters are raw encoded tokens (use the encode_* / decode_* functions below).
struct request {
  std::uint32_t rpc = 0;
  std::optional<std::uint16_t> trid;
  std::vector<std::string> params;
  friend bool operator==(const request&, const request&) = default;
};

struct reply {
  int rc_com = 0;  // the communication layer's return code (0 = GRC_OK)
  std::optional<std::uint16_t> trid;
  int rc = 0;  // the RPC's return code
  std::vector<std::string> params;
  friend bool operator==(const reply&, const reply&) = default;
};

inline constexpr std::uint16_t max_trid = 32767;

std::string encode_request(const request& message, bool with_crc = false);
std::string encode_reply(const reply& message, bool with_crc = false);

// Parse one line (trailing CR/LF and a leading LF are accepted and ignored). A CRC field, when
// present, is checked (client_errc::crc_mismatch).
result<request> parse_request(std::string_view line);
result<reply> parse_reply(std::string_view line);

// CRC-16/ARC (poly 0x8005 reflected, init 0): crc16_arc("%R1P,0,11:0") == 22896.
std::uint16_t crc16_arc(std::string_view bytes) noexcept;

// Splits a parameter list on commas outside double-quoted strings.
result<std::vector<std::string>> split_params(std::string_view text);

// Value encodings. Doubles: the shortest decimal that round-trips (std::to_chars, fixed notation;
// never a fixed number of decimals). Longs: decimal. Booleans: 0/1. Strings: double quotes,
// backslash escapes (\" \\ and \xHH for control bytes). Hex bytes: single quotes, two upper-case
// hex digits per byte ('0A1F').
std::string encode_double(double value);  // throws std::invalid_argument when not finite
std::string encode_long(std::int64_t value);
std::string encode_bool(bool value);
std::string encode_string(std::string_view value);
std::string encode_hex(std::span<const std::uint8_t> bytes);

result<double> decode_double(std::string_view token);  // fixed or exponent notation; finite only
result<std::int64_t> decode_long(std::string_view token);
result<bool> decode_bool(std::string_view token);
result<std::string> decode_string(std::string_view token);  // a quoted string
result<std::vector<std::uint8_t>> decode_hex(std::string_view token);

// Splits a byte stream into GeoCOM lines. Accepts any fragmentation; a line ends at LF (a CR
// before it is dropped). Bytes before "%R1" on a line and lines without "%R1" (garbage, empty
// lines, a leading LF) are skipped. A line longer than `max_line` bytes yields one
// client_errc::line_too_long and is discarded up to its LF: memory stays bounded by the limit
// plus the lines already framed and not yet taken.
class line_framer {
 public:
  static constexpr std::size_t default_max_line = 64 * 1024;

  explicit line_framer(std::size_t max_line = default_max_line) : max_line_(max_line) {}

  void feed(std::string_view bytes);
  // The next complete line without its terminator (starting at "%R1"), an error, or nothing yet.
  std::optional<result<std::string>> next();

  // Bytes of the incomplete line being assembled.
  std::size_t pending() const noexcept { return partial_.size(); }
  void reset() noexcept;

 private:
  void finish_line();

  std::size_t max_line_;
  std::string partial_;
  bool discarding_ = false;
  std::deque<result<std::string>> ready_;
};

}  // namespace gyrorts::geocom

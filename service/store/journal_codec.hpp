// journal_codec.hpp: the journal's binary record format (length, CRC-32, type, payload) for fixes,
// station events, set-ups and the fused tracks' fixes.
#pragma once

#include "service/fix.hpp"
#include "service/setup_record.hpp"
#include "service/station_event.hpp"
#include "service/target_fix.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace gyrorts::service::store {

// A segment file opens with this 16-byte header: magic "GYRTSJNL", u32 version, u32 zero.
inline constexpr std::string_view journal_magic = "GYRTSJNL";
inline constexpr std::uint32_t journal_version = 1;
inline constexpr std::size_t journal_header_size = 16;

// Record layout (little-endian): u32 body length, u32 CRC-32 of the body, then the body: u8 type
// (1 fix, 2 event, 3 set-up, 4 fix with its geodetic position, 5 set-up with its face) and the
// payload. Fixes are written as type 4: type 1's payload followed by latitude, longitude,
// ellipsoidal height (f64 each). Type 1 records (journalled by earlier releases) are still read,
// with an unknown (NaN) geodetic position that the writer computes before storing them. Set-ups are
// written as type 5: type 3's first payload (through `quality`), the face (a string), then the
// control point version and the gyro calibration (i64 each). Type 3 records are still read, with
// or without those two trailing numbers (earlier releases wrote them, or not), with face "{}".
// Type 6, a fused track's fix: target, seq, epoch, position, geodetic position, covariance,
// velocity, the stations (u32 count, each a string) and the updating station. A body longer than
// this is corrupt.
inline constexpr std::size_t record_prefix_size = 8;
inline constexpr std::uint32_t max_record_body = 1u << 20;
// Each string is cut to this many bytes in the journal, so that a record (at most five strings)
// always fits in max_record_body and is never mistaken for a corrupt one.
inline constexpr std::size_t max_journal_string = 192u << 10;

// CRC-32 of the records: IEEE 802.3 / zlib / PNG (reflected polynomial 0xEDB88320, init and final
// XOR 0xFFFFFFFF); crc32("123456789") == 0xCBF43926. `seed` continues a previous value.
std::uint32_t crc32(std::string_view bytes, std::uint32_t seed = 0);

enum class record_type : std::uint8_t {
  fix = 1,
  event = 2,
  setup = 3,
  fix_geodetic = 4,
  setup_face = 5,
  target_fix = 6
};

using journal_entry =
    std::variant<service::fix, service::station_event, service::setup_record, service::target_fix>;

std::string journal_header();
bool is_journal_header(std::string_view bytes);

// Appends one complete record (prefix and body) to `out`.
void encode_record(const service::fix& f, std::string& out);
void encode_record(const service::station_event& e, std::string& out);
void encode_record(const service::setup_record& s, std::string& out);
void encode_record(const service::target_fix& f, std::string& out);
void encode_record(const journal_entry& entry, std::string& out);

// Decodes the record at the start of `bytes`. Returns the entry and the bytes it used, or nothing
// when the record is incomplete (a torn tail), its CRC does not match, or its body is malformed.
struct decoded_record {
  journal_entry entry;
  std::size_t size = 0;
};
std::optional<decoded_record> decode_record(std::string_view bytes);

}  // namespace gyrorts::service::store

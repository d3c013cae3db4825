// geocom_fuzz.cpp: libFuzzer target for the GeoCOM line framer, the reply parser and typed replies.
#include "drivers/geocom/codec.hpp"
#include "drivers/geocom/rpc_aut.hpp"
#include "drivers/geocom/rpc_bap_mot.hpp"
#include "drivers/geocom/rpc_com.hpp"
#include "drivers/geocom/rpc_tmc.hpp"
#include "drivers/geocom/rpc_vendor.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {

using namespace gyrorts::geocom;

void check(bool condition) {
  if (!condition) __builtin_trap();
}

void exercise_reply(const reply& r) {
  // Round trip: what parsed must encode and parse back to the same message (a reply is always
  // encoded with a trid field, 0 when it had none).
  reply normalised = r;
  normalised.trid = r.trid.value_or(0);
  auto again = parse_reply(encode_reply(r));
  check(again.has_value() && *again == normalised);
  auto with_crc = parse_reply(encode_reply(r, true));
  check(with_crc.has_value() && with_crc->params == r.params && with_crc->rc == r.rc);
  // Typed parsers must return a value or an error, never crash.
  (void)parse_rc_only(r);
  (void)parse_tmc_get_full_meas(r);
  (void)parse_tmc_get_angle1(r);
  (void)parse_tmc_get_angle5(r);
  (void)parse_tmc_get_coordinate(r);
  (void)parse_tmc_get_simple_mea(r);
  (void)parse_tmc_get_station(r);
  (void)parse_tmc_get_prism_corr(r);
  (void)parse_tmc_quick_dist(r);
  (void)parse_csv_get_instrument_name(r);
  (void)parse_csv_get_instrument_no(r);
  (void)parse_csv_get_int_temp(r);
  (void)parse_csv_check_power(r);
  (void)parse_com_get_sw_version(r);
  (void)parse_csv_get_sw_version(r);
  (void)parse_csv_get_device_config(r);
  (void)parse_com_get_double_precision(r);
  (void)parse_mot_read_lock_status(r);
  (void)parse_aus_get_user_lock_state(r);
  (void)parse_gyr_get_north_seek_result(r);
  (void)parse_lev_get_status(r);
  for (const std::string& p : r.params) {
    (void)decode_double(p);
    (void)decode_long(p);
    (void)decode_bool(p);
    if (auto s = decode_string(p)) check(*decode_string(encode_string(*s)) == *s);
    (void)decode_hex(p);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks the chunk size, so fragmentation is fuzzed too.
  const std::size_t chunk = static_cast<std::size_t>(data[0] % 17) + 1;
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  line_framer framer(4096);
  for (std::size_t at = 0; at < bytes.size(); at += chunk) {
    framer.feed(bytes.substr(at, chunk));
    check(framer.pending() <= 4096);
    while (auto line = framer.next()) {
      if (!*line) continue;
      check((*line)->size() <= 4096);
      if (auto r = parse_reply(**line)) exercise_reply(*r);
      if (auto q = parse_request(**line)) {
        auto again = parse_request(encode_request(*q));
        check(again.has_value() && *again == *q);
        // With a CRC field the request must parse back too (the CRC is checked on the way in).
        auto with_crc = parse_request(encode_request(*q, true));
        check(with_crc.has_value() && with_crc->params == q->params && with_crc->rpc == q->rpc);
      }
    }
  }
  // The whole input as one line as well, and through a framer with a tiny line limit (the
  // discard path of over-long lines).
  if (auto r = parse_reply(bytes)) exercise_reply(*r);
  line_framer small(32);
  small.feed(bytes);
  check(small.pending() <= 32);
  while (auto line = small.next())
    if (*line) check((*line)->size() <= 32);
  (void)split_params(bytes);
  return 0;
}

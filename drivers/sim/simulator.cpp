// simulator.cpp: one framed GeoCOM line in, the bytes of its reply out (with the link faults).
#include "drivers/sim/simulator.hpp"

#include "drivers/geocom/errc.hpp"
#include "drivers/sim/engine_detail.hpp"

#include <algorithm>

namespace gyrorts::sim {
namespace {

constexpr std::uint64_t garbage_salt = 0x9e3779b97f4a7c15ULL;
constexpr std::size_t overlong_bytes = 70 * 1024;
constexpr int rc_checksum = static_cast<int>(geocom::errc::com_srvr_rx_checksum_error);

}  // namespace

bool has_crc_field(std::string_view line) {
  const auto colon = line.find(':');
  const auto head = line.substr(0, colon);
  return std::count(head.begin(), head.end(), ',') >= 3;
}

simulator::simulator(nlohmann::json document, std::uint64_t seed, const std::string& truth_log_path,
                     time_base clock)
    : document_(std::move(document)),
      clock_(clock),
      engine_(parse_scene(document_), seed),
      log_(truth_log_path),
      garbage_bytes_(seed ^ garbage_salt) {}

std::string simulator::encode(const geocom::reply& reply, bool with_crc) {
  std::string bytes = geocom::encode_reply(reply, with_crc);
  if (faults_.garbage.empty()) return bytes;
  const auto mode = faults_.garbage.front();
  faults_.garbage.pop_front();
  switch (mode) {
    case garbage_mode::line: {
      // Looks like a reply, decodes as none: the client's parser must refuse it.
      std::string junk = "%R1P,0,";
      for (int i = 0; i < 12; ++i)
        junk.push_back(static_cast<char>(0x80 | (garbage_bytes_() & 0x7f)));
      return junk + ":#!\r\n";
    }
    case garbage_mode::noise: {
      // Line noise before a valid reply: a robust framer skips it.
      std::string junk;
      for (int i = 0; i < 24; ++i) {
        char c = static_cast<char>(garbage_bytes_() & 0xff);
        if (c == '\n' || c == '\r' || c == '%') c = '~';
        junk.push_back(c);
      }
      return junk + bytes;
    }
    case garbage_mode::overlong:
      // More than a line may hold, then the reply: the framer must bound its memory.
      return std::string(overlong_bytes, 'x') + "\r\n" + bytes;
  }
  return bytes;
}

outgoing simulator::on_line(const geocom::result<std::string>& line) {
  const sim_time now = clock_.now();
  engine_output served;
  bool crc = false;
  if (!line) {
    served = engine_.undecodable(now);
  } else {
    crc = has_crc_field(*line);
    auto request = geocom::parse_request(*line);
    if (!request) {
      served = engine_.undecodable(now);
      if (request.error() == geocom::client_errc::crc_mismatch) {
        served.reply.rc = rc_checksum;
      }
    } else {
      ++requests_;
      served = engine_.handle(*request, now);
      log_.write(engine_, served, clock_);
    }
  }
  return {encode(served.reply, crc), served.send_at};
}

}  // namespace gyrorts::sim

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
    : document_(std::move(document)), clock_(clock), log_(truth_log_path) {
  const scene s = parse_scene(document_);
  truth_ = std::make_shared<truth_model>(s);
  const std::size_t n = stations_of(s).size();
  links_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t own = station_seed(seed, i);
    links_[i].engine = std::make_unique<instrument_engine>(station_view(s, i), own, truth_, i);
    links_[i].garbage_bytes.seed(own ^ garbage_salt);
  }
}

void simulator::apply_params(const scene& updated) {
  const sim_time t = now();
  for (std::size_t i = 0; i < links_.size(); ++i) {
    links_[i].engine->apply_params(t, station_view(updated, i));
  }
}

std::uint64_t simulator::requests() const {
  std::uint64_t total = 0;
  for (const auto& l : links_) total += l.requests;
  return total;
}

std::string simulator::encode(link& l, const geocom::reply& reply, bool with_crc) {
  std::string bytes = geocom::encode_reply(reply, with_crc);
  if (l.faults.garbage.empty()) return bytes;
  const auto mode = l.faults.garbage.front();
  l.faults.garbage.pop_front();
  switch (mode) {
    case garbage_mode::line: {
      // Looks like a reply, decodes as none: the client's parser must refuse it.
      std::string junk = "%R1P,0,";
      for (int i = 0; i < 12; ++i)
        junk.push_back(static_cast<char>(0x80 | (l.garbage_bytes() & 0x7f)));
      return junk + ":#!\r\n";
    }
    case garbage_mode::noise: {
      // Line noise before a valid reply: a robust framer skips it.
      std::string junk;
      for (int i = 0; i < 24; ++i) {
        char c = static_cast<char>(l.garbage_bytes() & 0xff);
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

outgoing simulator::on_line(std::size_t station, const geocom::result<std::string>& line) {
  auto& l = links_.at(station);
  auto& engine = *l.engine;
  const sim_time now = clock_.now();
  engine_output served;
  bool crc = false;
  if (!line) {
    served = engine.undecodable(now);
  } else {
    crc = has_crc_field(*line);
    auto request = geocom::parse_request(*line);
    if (!request) {
      served = engine.undecodable(now);
      if (request.error() == geocom::client_errc::crc_mismatch) {
        served.reply.rc = rc_checksum;
      }
    } else {
      ++l.requests;
      served = engine.handle(*request, now);
      log_.write(engine, served, clock_);
    }
  }
  return {encode(l, served.reply, crc), served.send_at};
}

}  // namespace gyrorts::sim

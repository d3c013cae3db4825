// simulator.hpp: one running simulator: the engine, its clock, the truth log, the faults the
// control endpoint injects, and the link to the GeoCOM session (all on one thread).
#pragma once

#include "drivers/geocom/codec.hpp"
#include "drivers/sim/engine.hpp"
#include "drivers/sim/scene.hpp"
#include "drivers/sim/sim_clock.hpp"
#include "drivers/sim/truth_log.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <functional>
#include <random>
#include <string>

namespace gyrorts::sim {

// Faults of the link, applied by the GeoCOM session.
enum class garbage_mode { line, noise, overlong };

struct link_faults {
  sim_time stall_until{0};           // no reply leaves before this
  std::deque<garbage_mode> garbage;  // each applies to the next reply
};

// What the session sends for one framed line.
struct outgoing {
  std::string bytes;    // possibly garbage, possibly nothing (no reply)
  sim_time send_at{0};  // not before (latency, motion, rate limit)
};

class simulator {
 public:
  // `document` is the scene as read (kept so that POST /params can patch it).
  simulator(nlohmann::json document, std::uint64_t seed, const std::string& truth_log_path,
            time_base clock = time_base{});

  // One framed line (without its terminator) or a framer error: the reply to send.
  outgoing on_line(const geocom::result<std::string>& line);

  instrument_engine& engine() { return engine_; }
  const time_base& clock() const { return clock_; }
  sim_time now() const { return clock_.now(); }
  const nlohmann::json& document() const { return document_; }
  void set_document(nlohmann::json document) { document_ = std::move(document); }
  link_faults& faults() { return faults_; }
  const truth_log& log() const { return log_; }

  // The GeoCOM server registers how to drop its client; returns whether one was connected.
  void set_dropper(std::function<bool()> dropper) { dropper_ = std::move(dropper); }
  bool drop_client() { return dropper_ ? dropper_() : false; }
  void set_connected(bool connected) {
    connected_ = connected;
    if (connected) ++connections_;
  }
  bool connected() const { return connected_; }
  std::uint64_t connections() const { return connections_; }
  std::uint64_t requests() const { return requests_; }

 private:
  std::string encode(const geocom::reply& reply, bool with_crc);

  nlohmann::json document_;
  time_base clock_;
  instrument_engine engine_;
  truth_log log_;
  link_faults faults_;
  std::mt19937_64 garbage_bytes_;
  std::function<bool()> dropper_;
  bool connected_ = false;
  std::uint64_t connections_ = 0;
  std::uint64_t requests_ = 0;
};

// True when a request line carries the CRC field ("%R1Q,<rpc>,<trid>,<crc>:").
bool has_crc_field(std::string_view line);

}  // namespace gyrorts::sim

// simulator.hpp: one running simulator: one engine per station on one shared truth, their clock,
// the truth log, the faults the control endpoint injects, and the link of each station to its
// GeoCOM session (all on one thread).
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
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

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
  // `document` is the scene as read (kept so that POST /params can patch it). Every station of the
  // scene gets its own instrument (seeded by station_seed), link faults and client; they share the
  // clock, the truth and the truth log.
  simulator(nlohmann::json document, std::uint64_t seed, const std::string& truth_log_path,
            time_base clock = time_base{});

  std::size_t station_count() const { return links_.size(); }
  std::optional<std::size_t> find_station(std::string_view id) const {
    return truth_->find_station(id);
  }
  const std::string& station_id(std::size_t station) const { return truth_->station_id(station); }

  // One framed line (without its terminator) or a framer error on station `station`'s link: the
  // reply to send. Without a station: the first.
  outgoing on_line(std::size_t station, const geocom::result<std::string>& line);
  outgoing on_line(const geocom::result<std::string>& line) { return on_line(0, line); }

  instrument_engine& engine(std::size_t station = 0) { return *links_.at(station).engine; }
  const truth_model& truth() const { return *truth_; }
  const time_base& clock() const { return clock_; }
  sim_time now() const { return clock_.now(); }
  const nlohmann::json& document() const { return document_; }
  void set_document(nlohmann::json document) { document_ = std::move(document); }
  // POST /params: the run-time sections of `updated` to every instrument, each as its station sees
  // the scene.
  void apply_params(const scene& updated);
  link_faults& faults(std::size_t station = 0) { return links_.at(station).faults; }
  const truth_log& log() const { return log_; }

  // Each GeoCOM server registers how to drop its client; returns whether one was connected.
  void set_dropper(std::size_t station, std::function<bool()> dropper) {
    links_.at(station).dropper = std::move(dropper);
  }
  void set_dropper(std::function<bool()> dropper) { set_dropper(0, std::move(dropper)); }
  bool drop_client(std::size_t station = 0) {
    auto& l = links_.at(station);
    return l.dropper ? l.dropper() : false;
  }
  void set_connected(std::size_t station, bool connected) {
    auto& l = links_.at(station);
    l.connected = connected;
    if (connected) ++l.connections;
  }
  void set_connected(bool connected) { set_connected(0, connected); }
  bool connected(std::size_t station = 0) const { return links_.at(station).connected; }
  std::uint64_t connections(std::size_t station = 0) const {
    return links_.at(station).connections;
  }
  std::uint64_t requests(std::size_t station) const { return links_.at(station).requests; }
  // Every station's requests.
  std::uint64_t requests() const;

 private:
  // One station's instrument and the link to it.
  struct link {
    std::unique_ptr<instrument_engine> engine;
    link_faults faults;
    std::mt19937_64 garbage_bytes;
    std::function<bool()> dropper;
    bool connected = false;
    std::uint64_t connections = 0;
    std::uint64_t requests = 0;
  };
  std::string encode(link& l, const geocom::reply& reply, bool with_crc);

  nlohmann::json document_;
  time_base clock_;
  std::shared_ptr<truth_model> truth_;
  std::vector<link> links_;
  truth_log log_;
};

// True when a request line carries the CRC field ("%R1Q,<rpc>,<trid>,<crc>:").
bool has_crc_field(std::string_view line);

}  // namespace gyrorts::sim

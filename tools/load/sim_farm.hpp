// sim_farm.hpp: N simulated gyro RTSs in this process (the gyrorts_sim engine), one GeoCOM port
// each on 127.0.0.1, all served by one thread; every measurement's epoch is kept per station.
#pragma once

#include "drivers/sim/simulator.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace gyrorts::load {

// The simulator's measurement epochs (UTC microseconds since 1970) of each station, the recent
// ones only; written by the farm's thread, read by the stream clients' threads.
class epoch_index {
 public:
  explicit epoch_index(std::size_t stations);
  // Now on the simulators' axis (steady clock, as UTC microseconds): what a fix's receipt is
  // stamped with, so that wall-clock steps or slews do not enter the end-to-end latency.
  std::int64_t now_utc_us() const {
    return reference_.to_utc(reference_.now()).time_since_epoch().count();
  }
  void add(std::size_t station, std::int64_t utc_us);
  // The epoch nearest to `t_us` within `tolerance_us`, if any.
  std::optional<std::int64_t> nearest(std::size_t station, std::int64_t t_us,
                                      std::int64_t tolerance_us) const;

 private:
  static constexpr std::size_t ring = 1024;  // 51 s at 20 Hz
  struct station_ring {
    mutable std::mutex mutex;
    std::array<std::int64_t, ring> epochs{};
    std::uint64_t written = 0;
  };
  std::vector<std::unique_ptr<station_ring>> rings_;
  sim::time_base reference_;  // booted with the first simulator, as each simulator's own
};

struct farm_options {
  std::size_t stations = 1;
  double rate_hz = 20.0;        // the instruments' max_rate_hz
  double latency_ms = 0.0;      // the instruments' reply latency
  std::string scene_path;       // base scene (config/scenes/demo-face.json)
  std::uint16_t port_base = 0;  // 0: free ports
};

// The load scene of station k: the base scene with its own seed, id, rate and latency, no
// tracking skew, no occlusion (the shearer stays in sight: a steady stream of fixes).
nlohmann::json load_scene(const nlohmann::json& base, std::size_t k, const farm_options& options);
// "load-0001" for k = 0; station_index("load-0001") = 0, or -1.
std::string station_id(std::size_t k);
long station_index(std::string_view id);

class sim_farm {
 public:
  sim_farm(const farm_options& options, epoch_index& epochs);
  ~sim_farm();
  sim_farm(const sim_farm&) = delete;
  sim_farm& operator=(const sim_farm&) = delete;

  const std::vector<std::uint16_t>& ports() const { return ports_; }
  void start();
  void stop();
  std::uint64_t requests() const { return requests_.load(); }
  std::uint64_t measurements() const { return measurements_.load(); }

 private:
  struct instrument;
  boost::asio::awaitable<void> accept_loop(instrument& in);
  boost::asio::awaitable<void> session(instrument& in, boost::asio::ip::tcp::socket socket,
                                       std::uint64_t generation);

  boost::asio::io_context io_;
  epoch_index& epochs_;
  std::vector<std::unique_ptr<instrument>> instruments_;
  std::vector<std::uint16_t> ports_;
  std::thread thread_;
  std::atomic<std::uint64_t> requests_{0};
  std::atomic<std::uint64_t> measurements_{0};
};

}  // namespace gyrorts::load

// truth_log.hpp: the truth log (--truth-log FILE): one JSON line per observation served and per
// north seek, with the prism's true position and the epoch, flushed line by line. One log for every
// station of the scene: each line names its station and carries that station's truth.
#pragma once

#include "drivers/sim/engine.hpp"
#include "drivers/sim/sim_clock.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <fstream>
#include <string>

namespace gyrorts::sim {

// {"kind":"observation", "seq", "station", "rpc", "rc", "prism", "t", "t_distance",
//  "instrument_ms", "true", "true_at_distance", "station_truth", "served": {"hz","v","slope"}}
nlohmann::ordered_json observation_line(const instrument_engine& engine,
                                        const served_observation& o, const time_base& clock,
                                        std::uint64_t seq);
// {"kind":"north_seek", "seq", "station", "t", "hz", "gyro_azimuth", "true_gyro_azimuth",
//  "convergence_rad", "true_constant_rad", "orientation_rad", "station_truth"}
nlohmann::ordered_json north_seek_line(const instrument_engine& engine, const served_north_seek& n,
                                       const time_base& clock, std::uint64_t seq);

class truth_log {
 public:
  // An empty path: no log. Throws std::runtime_error when the file cannot be opened.
  explicit truth_log(const std::string& path);

  bool enabled() const { return out_.is_open(); }
  void write(const instrument_engine& engine, const engine_output& served, const time_base& clock);
  std::uint64_t lines() const { return seq_; }

 private:
  void put(const nlohmann::ordered_json& line);

  std::ofstream out_;
  std::uint64_t seq_ = 0;
};

}  // namespace gyrorts::sim

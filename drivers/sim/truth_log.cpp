// truth_log.cpp: JSON lines of what the instrument served against the truth.
#include "drivers/sim/truth_log.hpp"

#include <nlohmann/json.hpp>

#include <stdexcept>

namespace gyrorts::sim {
namespace {

nlohmann::ordered_json point_json(const geo::grid_point& p) {
  return {{"northing", p.northing}, {"easting", p.easting}, {"height", p.height}};
}

nlohmann::ordered_json station_json(const station_epoch& s) {
  return {{"northing", s.position.northing},
          {"easting", s.position.easting},
          {"height", s.position.height},
          {"orientation_rad", s.orientation}};
}

}  // namespace

nlohmann::ordered_json observation_line(const instrument_engine& engine,
                                        const served_observation& o, const time_base& clock,
                                        std::uint64_t seq) {
  const auto& truth = engine.truth();
  nlohmann::ordered_json line = {{"kind", "observation"},
                                 {"seq", seq},
                                 {"station", engine.station_id()},
                                 {"rpc", o.rpc},
                                 {"rc", o.rc},
                                 {"t", format_iso8601(clock.to_utc(o.angle_epoch))},
                                 {"instrument_ms", o.instrument_ms}};
  line["t_distance"] = o.distance_epoch
                           ? nlohmann::ordered_json(format_iso8601(clock.to_utc(*o.distance_epoch)))
                           : nullptr;
  if (o.prism) {
    line["prism"] = truth.prisms()[*o.prism].params.id;
    line["true"] = point_json(truth.mark_at(*o.prism, o.angle_epoch));
    line["true_at_distance"] =
        o.distance_epoch ? point_json(truth.mark_at(*o.prism, *o.distance_epoch)) : nullptr;
  } else {
    line["prism"] = nullptr;
    line["true"] = nullptr;
    line["true_at_distance"] = nullptr;
  }
  line["station_truth"] = station_json(engine.station_truth(o.angle_epoch));
  line["served"] = {{"hz", o.hz}, {"v", o.v}};
  line["served"]["slope"] = o.slope ? nlohmann::ordered_json(*o.slope) : nullptr;
  return line;
}

nlohmann::ordered_json north_seek_line(const instrument_engine& engine, const served_north_seek& n,
                                       const time_base& clock, std::uint64_t seq) {
  return {{"kind", "north_seek"},
          {"seq", seq},
          {"station", engine.station_id()},
          {"t", format_iso8601(clock.to_utc(n.epoch))},
          {"hz", n.hz},
          {"gyro_azimuth", n.gyro_azimuth},
          {"true_gyro_azimuth", n.true_gyro_azimuth},
          {"convergence_rad", n.convergence},
          {"true_constant_rad", n.true_constant},
          {"orientation_rad", n.orientation},
          {"station_truth", station_json(engine.station_truth(n.epoch))}};
}

truth_log::truth_log(const std::string& path) {
  if (path.empty()) return;
  out_.open(path, std::ios::out | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot open the truth log " + path);
}

void truth_log::put(const nlohmann::ordered_json& line) {
  out_ << line.dump() << '\n';
  out_.flush();
}

void truth_log::write(const instrument_engine& engine, const engine_output& served,
                      const time_base& clock) {
  if (!enabled()) return;
  if (served.observation) put(observation_line(engine, *served.observation, clock, ++seq_));
  if (served.north_seek) put(north_seek_line(engine, *served.north_seek, clock, ++seq_));
}

}  // namespace gyrorts::sim

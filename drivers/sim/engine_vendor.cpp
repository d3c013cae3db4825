// engine_vendor.cpp: the vendor extensions: the gyro's north seek (31001, 31002) and the levelling
// device (31003, 31004), both slowed down or sped up by the scene's time scale.
#include "drivers/geocom/rpc_vendor.hpp"
#include "drivers/sim/engine.hpp"
#include "drivers/sim/engine_detail.hpp"
#include "geo/angles.hpp"

#include <cmath>

namespace gyrorts::sim {

using namespace detail;

engine_output instrument_engine::on_start_north_seek(const geocom::request&, sim_time now) {
  if (motors_busy(now)) return reply_rc(rc_mot_busy, now);
  if (!compensated()) return reply_rc(rc_instrument_tilt, now);
  lose_lock(now);
  const auto& station = station_truth(now);
  const double gamma = geodesy_.factors_at(station.position).convergence;
  const double omega = station.orientation;
  const double delta = scene_.gyro.true_constant;
  // Gyro north (gyro azimuth 0) is true azimuth Delta, grid azimuth Delta - gamma, circle reading
  // Delta - gamma - omega. The telescope stops near it.
  const double offset = random_.uniform(-scene_.gyro.pointing_spread, scene_.gyro.pointing_spread);
  const double noise = random_.normal(scene_.gyro.run_sigma);
  const double res = scene_.rts.angle_resolution;
  const double hz = geo::normalize_2pi(quantize(delta - gamma - omega + offset, res));
  pointing_ = {hz, geo::pi / 2.0};
  const double true_gyro = geo::normalize_2pi(hz + omega + gamma - delta);

  gyro_ = gyro_run{};
  gyro_.state = op_state::running;
  gyro_.start = now;
  gyro_.end = now + from_seconds(scene_.gyro.duration / scene_.time_scale);
  gyro_.hz = hz;
  gyro_.gyro_azimuth = geo::normalize_2pi(quantize(true_gyro + noise, res));
  gyro_.record = {gyro_.end, hz, gyro_.gyro_azimuth, true_gyro, gamma, delta, omega};
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_get_north_seek_result(const geocom::request&, sim_time now) {
  geocom::gyr_get_north_seek_result_reply x;
  x.state = static_cast<geocom::north_seek_state>(gyro_.state);
  engine_output out;
  switch (gyro_.state) {
    case op_state::idle:
    case op_state::failed:
      break;
    case op_state::running:
      x.hz = gyro_.hz;
      x.elapsed = std::chrono::milliseconds(
          std::llround(to_seconds(now - gyro_.start) * scene_.time_scale * 1000.0));
      break;
    case op_state::done:
      x.hz = gyro_.hz;
      x.gyro_azimuth = gyro_.gyro_azimuth;
      x.sigma = scene_.gyro.reported_sigma;
      x.elapsed = std::chrono::milliseconds(std::llround(scene_.gyro.duration * 1000.0));
      break;
  }
  out = reply_with(geocom::to_reply(x), now);
  if (gyro_.state == op_state::done && !gyro_.logged) {
    gyro_.logged = true;
    out.north_seek = gyro_.record;
  }
  return out;
}

engine_output instrument_engine::on_lev_get_status(const geocom::request&, sim_time now) {
  const auto inc = current_incline();
  const double res = scene_.rts.angle_resolution;
  geocom::lev_get_status_reply x{rc_ok, static_cast<geocom::levelling_state>(levelling_.state),
                                 quantize(inc.cross, res), quantize(inc.length, res),
                                 scene_.rts.compensator_range};
  return reply_with(geocom::to_reply(x), now);
}

engine_output instrument_engine::on_lev_start(const geocom::request&, sim_time now) {
  if (gyro_.state == op_state::running && now < gyro_.end) return reply_rc(rc_mot_busy, now);
  if (levelling_.state == op_state::running) return reply_rc(rc_ok, now);
  lose_lock(now);
  levelling_.state = op_state::running;
  levelling_.start = now;
  levelling_.end = now + from_seconds(scene_.levelling.duration / scene_.time_scale);
  levelling_.tilt_x = random_.normal(scene_.levelling.residual_sigma);
  levelling_.tilt_y = random_.normal(scene_.levelling.residual_sigma);
  return reply_rc(rc_ok, now);
}

}  // namespace gyrorts::sim

// engine_measure.cpp: the TMC RPCs: angles, distances (single and tracking, rate limit, epoch
// skew), coordinates, station and EDM settings, with tilt, noise and resolution.
#include "drivers/geocom/rpc_tmc.hpp"
#include "drivers/sim/engine.hpp"
#include "drivers/sim/engine_detail.hpp"
#include "geo/angles.hpp"

#include <algorithm>
#include <cmath>

namespace gyrorts::sim {

using namespace detail;

namespace {
constexpr double incline_accuracy = 1.5e-6;  // rad, the compensator's own accuracy
}

incline instrument_engine::current_incline() const {
  return incline_at(tilt_x_, tilt_y_, pointing_.hz);
}

bool instrument_engine::compensated() const {
  return std::hypot(tilt_x_, tilt_y_) <= scene_.rts.compensator_range;
}

std::optional<std::size_t> instrument_engine::prism_in_view(sim_time t) const {
  if (lock_.locked) return lock_.prism;
  const double half = settings_.atr_user ? scene_.atr.fov : scene_.rts.edm_beam;
  return nearest_in_window(t, pointing_, hz_half_for(half, pointing_.v), half);
}

void instrument_engine::measure_angles(sim_time t, measured& m) {
  m.angle_epoch = t;
  const auto prism = prism_in_view(t);
  double hz = pointing_.hz, v = pointing_.v;
  if (face_two()) to_face_two(hz, v);  // back to face I (the map is its own inverse)
  if (prism && (lock_.locked || settings_.atr_user)) {
    const auto d = direction_to(*prism, t);
    hz = d.hz;
    v = d.v;
    m.prism = prism;
  }
  const bool full = compensated();
  if (!(settings_.incline_switch && full)) {
    const auto e = tilt_error(incline_at(tilt_x_, tilt_y_, hz), v);
    hz += e.hz;
    v += e.v;
  }
  hz += random_.normal(scene_.rts.angle_sigma);
  v += random_.normal(scene_.rts.angle_sigma);
  if (face_two()) to_face_two(hz, v);
  m.hz = geo::normalize_2pi(quantize(hz, scene_.rts.angle_resolution));
  m.v = quantize(v, scene_.rts.angle_resolution);
  m.inc = current_incline();
  m.inc.cross = quantize(m.inc.cross, scene_.rts.angle_resolution);
  m.inc.length = quantize(m.inc.length, scene_.rts.angle_resolution);
  m.rc = (settings_.incline_switch && !full) ? rc_no_full_correction : rc_ok;
}

instrument_engine::stored_distance instrument_engine::measure_distance(sim_time t) {
  stored_distance out;
  out.epoch = t;
  const auto prism = prism_in_view(t);
  if (!prism) return out;
  const auto d = direction_to(*prism, t);
  const auto& rts = scene_.rts;
  const double sigma = rts.distance_sigma_a + rts.distance_sigma_ppm * 1e-6 * d.slope;
  const double constant_error =
      settings_.prism_corr - truth_->prisms()[*prism].params.prism_constant;
  out.slope = quantize(d.slope + random_.normal(sigma) + constant_error, rts.distance_resolution);
  out.prism = prism;
  return out;
}

sim_time instrument_engine::rate_limited(sim_time now) {
  const sim_time period = from_seconds(1.0 / scene_.rts.max_rate_hz);
  sim_time epoch = now;
  if (last_distance_epoch_ && *last_distance_epoch_ + period > epoch) {
    epoch = *last_distance_epoch_ + period;
  }
  last_distance_epoch_ = epoch;
  return epoch;
}

instrument_engine::measured instrument_engine::take_measurement(sim_time now, bool with_distance,
                                                                sim_time& send_at) {
  measured m;
  sim_time epoch = now;
  if (with_distance && tracking_) {
    epoch = rate_limited(now);
    update_lock(epoch);
  }
  measure_angles(epoch, m);
  if (with_distance) {
    if (tracking_) distance_ = measure_distance(epoch - from_seconds(scene_.rts.tracking_skew));
    if (distance_ && distance_->slope) {
      m.slope = distance_->slope;
      m.distance_epoch = distance_->epoch;
      if (!m.prism) m.prism = distance_->prism;
    }
  }
  const bool full = m.rc == rc_ok;
  if (with_distance && !m.slope) m.rc = full ? rc_angle_ok : rc_angle_not_full_corr;
  send_at = epoch + from_seconds(scene_.rts.latency);
  return m;
}

served_observation instrument_engine::record(std::uint32_t rpc, const measured& m) const {
  served_observation o;
  o.rpc = rpc;
  o.rc = m.rc;
  o.prism = m.prism;
  o.angle_epoch = m.angle_epoch;
  o.distance_epoch = m.distance_epoch;
  o.instrument_ms = instrument_ms(m.distance_epoch.value_or(m.angle_epoch));
  o.hz = m.hz;
  o.v = m.v;
  o.slope = m.slope;
  return o;
}

engine_output instrument_engine::on_get_angle1(const geocom::request& r, sim_time now) {
  if (!args(r).integer(0)) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_tmc_busy, now);
  sim_time send_at{};
  const auto m = take_measurement(now, false, send_at);
  const std::chrono::milliseconds t{instrument_ms(m.angle_epoch)};
  geocom::tmc_get_angle1_reply x{m.rc,
                                 m.hz,
                                 m.v,
                                 scene_.rts.angle_sigma,
                                 t,
                                 m.inc.cross,
                                 m.inc.length,
                                 incline_accuracy,
                                 t,
                                 face_two() ? 1 : 0};
  auto out = reply_with(geocom::to_reply(x), now);
  out.observation = record(r.rpc, m);
  return out;
}

engine_output instrument_engine::on_get_angle5(const geocom::request& r, sim_time now) {
  if (!args(r).integer(0)) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_tmc_busy, now);
  sim_time send_at{};
  const auto m = take_measurement(now, false, send_at);
  auto out = reply_with(geocom::to_reply(geocom::tmc_get_angle5_reply{m.rc, m.hz, m.v}), now);
  out.observation = record(r.rpc, m);
  return out;
}

engine_output instrument_engine::on_get_simple_mea(const geocom::request& r, sim_time now) {
  const args a(r);
  if (!a.integer(0) || !a.integer(1)) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_tmc_busy, now);
  sim_time send_at{};
  const auto m = take_measurement(now, true, send_at);
  auto out = reply_with(
      geocom::to_reply(geocom::tmc_get_simple_mea_reply{m.rc, m.hz, m.v, m.slope.value_or(0.0)}),
      send_at - from_seconds(scene_.rts.latency));
  out.observation = record(r.rpc, m);
  return out;
}

engine_output instrument_engine::on_get_full_meas(const geocom::request& r, sim_time now) {
  const args a(r);
  if (!a.integer(0) || !a.integer(1)) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_tmc_busy, now);
  sim_time send_at{};
  const auto m = take_measurement(now, true, send_at);
  const std::chrono::milliseconds t{instrument_ms(m.distance_epoch.value_or(m.angle_epoch))};
  geocom::tmc_get_full_meas_reply x{m.rc,
                                    m.hz,
                                    m.v,
                                    scene_.rts.angle_sigma,
                                    m.inc.cross,
                                    m.inc.length,
                                    incline_accuracy,
                                    m.slope.value_or(0.0),
                                    t};
  auto out = reply_with(geocom::to_reply(x), send_at - from_seconds(scene_.rts.latency));
  out.observation = record(r.rpc, m);
  return out;
}

engine_output instrument_engine::on_quick_dist(const geocom::request& r, sim_time now) {
  if (motors_busy(now)) return reply_rc(rc_tmc_busy, now);
  const bool was_tracking = tracking_;
  tracking_ = true;
  sim_time send_at{};
  const auto m = take_measurement(now, true, send_at);
  tracking_ = was_tracking;
  auto out = reply_with(
      geocom::to_reply(geocom::tmc_quick_dist_reply{m.rc, m.hz, m.v, m.slope.value_or(0.0)}),
      send_at - from_seconds(scene_.rts.latency));
  out.observation = record(r.rpc, m);
  return out;
}

engine_output instrument_engine::on_get_coordinate(const geocom::request& r, sim_time now) {
  const args a(r);
  if (!a.integer(0) || !a.integer(1)) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_tmc_busy, now);
  sim_time send_at{};
  const auto m = take_measurement(now, true, send_at);
  geocom::tmc_get_coordinate_reply x;
  x.rc = m.rc;
  if (m.slope) {
    double hz = m.hz, v = m.v;
    if (v > geo::pi) to_face_two(hz, v);
    const double s = *m.slope, res = scene_.rts.coordinate_resolution;
    const double d = s * std::sin(v);
    x.e = quantize(settings_.e0 + d * std::sin(hz), res);
    x.n = quantize(settings_.n0 + d * std::cos(hz), res);
    x.h = quantize(settings_.h0 + settings_.hi + s * std::cos(v) - settings_.reflector_height, res);
    x.coord_time = std::chrono::milliseconds{instrument_ms(*m.distance_epoch)};
    x.e_cont = x.e;
    x.n_cont = x.n;
    x.h_cont = x.h;
    x.coord_cont_time = x.coord_time;
  }
  auto out = reply_with(geocom::to_reply(x), send_at - from_seconds(scene_.rts.latency));
  out.observation = record(r.rpc, m);
  return out;
}

engine_output instrument_engine::on_do_measure(const geocom::request& r, sim_time now) {
  const args a(r);
  const auto command = a.integer(0);
  if (!command || !a.integer(1)) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_tmc_busy, now);
  using prg = geocom::measure_prg;
  const bool continuous_edm = settings_.edm_mode >= 6 && settings_.edm_mode <= 9;
  switch (static_cast<prg>(*command)) {
    case prg::stop:
    case prg::clear:
      tracking_ = false;
      distance_.reset();
      return reply_rc(rc_ok, now);
    case prg::def_dist:
    case prg::do_measure:
      if (continuous_edm) {
        tracking_ = true;
        return reply_rc(rc_ok, now);
      } else {
        tracking_ = false;
        const sim_time epoch = rate_limited(now);
        update_lock(epoch);
        distance_ = measure_distance(epoch);
        return reply_rc(rc_ok, epoch);
      }
    case prg::trk_dist:
      // The TPS1200 and later families have no tracking program: only the default one with the
      // EDM in a continuous mode.
      if (!profile_has_tracking_program(scene_.identity.profile)) return reply_rc(rc_ivparam, now);
      tracking_ = true;
      return reply_rc(rc_ok, now);
    case prg::rtrk_dist:
    case prg::red_trk_dist:
      tracking_ = true;
      return reply_rc(rc_ok, now);
    case prg::signal:
    case prg::frequency:
      return reply_rc(rc_ok, now);
  }
  return reply_rc(rc_ivparam, now);
}

engine_output instrument_engine::on_set_orientation(const geocom::request& r, sim_time now) {
  const auto hz0 = args(r).real(0);
  if (!hz0) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_tmc_busy, now);
  const double omega = station_truth(now).orientation;
  truth_->set_orientation(station_, now, omega + pointing_.hz - *hz0);
  pointing_.hz = geo::normalize_2pi(*hz0);
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_set_station(const geocom::request& r, sim_time now) {
  const args a(r);
  const auto e = a.real(0), n = a.real(1), h = a.real(2), hi = a.real(3);
  if (!e || !n || !h || !hi) return reply_rc(rc_ivparam, now);
  settings_.e0 = *e;
  settings_.n0 = *n;
  settings_.h0 = *h;
  settings_.hi = *hi;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_get_station(const geocom::request&, sim_time now) {
  geocom::tmc_station x{rc_ok, settings_.e0, settings_.n0, settings_.h0, settings_.hi};
  return reply_with(geocom::to_reply(x), now);
}

engine_output instrument_engine::on_set_height(const geocom::request& r, sim_time now) {
  const auto h = args(r).real(0);
  if (!h || std::abs(*h) > 100.0) return reply_rc(rc_ivparam, now);
  settings_.reflector_height = *h;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_set_edm_mode(const geocom::request& r, sim_time now) {
  const auto mode = args(r).integer(0);
  if (!mode || *mode < 0 || *mode > 12) return reply_rc(rc_ivparam, now);
  settings_.edm_mode = *mode;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_set_incline_switch(const geocom::request& r, sim_time now) {
  const auto on = args(r).flag(0);
  if (!on) return reply_rc(rc_ivparam, now);
  settings_.incline_switch = *on;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_set_prism_corr(const geocom::request& r, sim_time now) {
  const auto c = args(r).real(0);
  if (!c || std::abs(*c) > 1.0) return reply_rc(rc_ivparam, now);
  settings_.prism_corr = *c;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_get_prism_corr(const geocom::request&, sim_time now) {
  return reply_with(geocom::to_reply(geocom::tmc_get_prism_corr_reply{rc_ok, settings_.prism_corr}),
                    now);
}

}  // namespace gyrorts::sim

// engine_aut.cpp: the telescope's geometry and motion, ATR acquisition, the lock that follows a
// moving prism, and the AUT/AUS/PowerSearch RPCs.
#include "drivers/geocom/typed_reply.hpp"
#include "drivers/sim/engine.hpp"
#include "drivers/sim/engine_detail.hpp"
#include "geo/angles.hpp"

#include <algorithm>
#include <cmath>

namespace gyrorts::sim {

using namespace detail;

namespace {

constexpr sim_time lock_step = std::chrono::milliseconds(20);
constexpr sim_time::rep max_lock_steps = 200000;

// Angular separation on the sky between two directions given as (hz, v).
double separation(double hz1, double v1, double hz2, double v2) {
  return std::hypot(geo::angle_difference(hz1, hz2) * std::sin(v1), v1 - v2);
}

}  // namespace

instrument_engine::direction instrument_engine::direction_to(std::size_t prism, sim_time t) const {
  const auto& station = station_truth(t);
  const auto params = geodesy_.reduction_at(station.position);
  const auto s = sight_between(station.position, station.orientation,
                               scene_.station.instrument_height, truth_->mark_at(prism, t),
                               truth_->prisms()[prism].params.reflector_height, params);
  return {s.hz, s.v, s.slope};
}

bool instrument_engine::visible(std::size_t prism, sim_time t) const {
  const auto d = direction_to(prism, t);
  if (d.slope > scene_.rts.max_range) return false;
  return !truth_->occluded(station_truth(t).position, truth_->prism_at(prism, t), t);
}

bool instrument_engine::in_window(const direction& d, const pointing& centre, double hz_half,
                                  double v_half) const {
  double hz = d.hz, v = d.v;
  if (centre.v > geo::pi) to_face_two(hz, v);
  return std::abs(geo::angle_difference(hz, centre.hz)) <= hz_half &&
         std::abs(v - centre.v) <= v_half;
}

std::vector<std::size_t> instrument_engine::all_in_window(sim_time t, const pointing& centre,
                                                          double hz_half, double v_half) const {
  std::vector<std::pair<double, std::size_t>> found;
  for (std::size_t i = 0; i < truth_->prisms().size(); ++i) {
    const auto d = direction_to(i, t);
    if (!in_window(d, centre, hz_half, v_half) || !visible(i, t)) continue;
    double hz = d.hz, v = d.v;
    if (centre.v > geo::pi) to_face_two(hz, v);
    found.emplace_back(separation(hz, v, centre.hz, centre.v), i);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::size_t> out;
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

std::optional<std::size_t> instrument_engine::nearest_in_window(sim_time t, const pointing& centre,
                                                                double hz_half,
                                                                double v_half) const {
  const auto all = all_in_window(t, centre, hz_half, v_half);
  if (all.empty()) return std::nullopt;
  return all.front();
}

void instrument_engine::point_at(std::size_t prism, sim_time t) {
  const auto d = direction_to(prism, t);
  double hz = d.hz, v = d.v;
  if (face_two()) to_face_two(hz, v);
  pointing_ = {hz, v};
}

double instrument_engine::motion_time(const pointing& from, const pointing& to) const {
  const double angle =
      std::max(std::abs(geo::angle_difference(to.hz, from.hz)), std::abs(to.v - from.v));
  return angle / scene_.rts.motor_speed;
}

void instrument_engine::lose_lock(sim_time at) {
  if (!lock_.locked) return;
  lock_.locked = false;
  lock_.lost_at = at;
}

std::int64_t instrument_engine::lock_status(sim_time now) const {
  if (lock_.locked) return 1;
  if (lock_.lost_at && now < *lock_.lost_at + from_seconds(scene_.atr.prediction_duration)) {
    return 2;
  }
  return 0;
}

void instrument_engine::update_lock(sim_time now) {
  if (!lock_.locked || now <= lock_.checked) return;
  sim_time step = lock_step;
  if ((now - lock_.checked) / step > max_lock_steps) step = (now - lock_.checked) / max_lock_steps;
  const std::size_t p = lock_.prism;
  auto previous = direction_to(p, lock_.checked);
  for (sim_time t = lock_.checked; t < now;) {
    const sim_time next = std::min(t + step, now);
    const auto d = direction_to(p, next);
    const double rate = separation(d.hz, d.v, previous.hz, previous.v) / to_seconds(next - t);
    if (rate > scene_.atr.max_angular_speed || !visible(p, next)) {
      double hz = previous.hz, v = previous.v;  // the telescope stays where it last saw it
      if (face_two()) to_face_two(hz, v);
      pointing_ = {hz, v};
      lock_.checked = next;
      lose_lock(next);
      return;
    }
    previous = d;
    t = next;
  }
  double hz = previous.hz, v = previous.v;
  if (face_two()) to_face_two(hz, v);
  pointing_ = {hz, v};
  lock_.checked = now;
}

instrument_engine::acquisition instrument_engine::acquire(sim_time start, sim_time end,
                                                          double hz_half, double v_half) {
  // The ATR sees what is in its window when it starts and follows it until it has centred it.
  const double fov = scene_.atr.fov;
  const auto candidates = all_in_window(
      start, pointing_, std::max(hz_half, hz_half_for(fov, pointing_.v)), std::max(v_half, fov));
  if (candidates.empty()) return {rc_no_target, std::nullopt};
  if (!random_.chance(scene_.atr.success_probability)) return {rc_no_target, std::nullopt};
  const std::size_t best = candidates.front();
  if (!visible(best, end)) return {rc_no_target, std::nullopt};
  point_at(best, end);
  const double fov_hz = hz_half_for(fov, pointing_.v);
  for (const auto other : candidates) {
    if (other != best && in_window(direction_to(other, end), pointing_, fov_hz, fov)) {
      return {rc_multiple_targets, std::nullopt};
    }
  }
  if (random_.chance(scene_.atr.false_multiple_probability)) {
    return {rc_multiple_targets, std::nullopt};
  }
  return {rc_ok, best};
}

engine_output instrument_engine::position(sim_time now, pointing target, std::int64_t atr) {
  lose_lock(now);
  target.hz = geo::normalize_2pi(target.hz);
  sim_time end = now + from_seconds(motion_time(pointing_, target));
  pointing_ = target;
  int rc = rc_ok;
  if (atr == 1) {
    const sim_time arrived = end;
    end += from_seconds(scene_.atr.fine_adjust_duration);
    rc = acquire(arrived, end, 0.0, 0.0).rc;
  }
  return reply_rc(rc, end);
}

engine_output instrument_engine::on_make_positioning(const geocom::request& r, sim_time now) {
  const args a(r);
  const auto hz = a.real(0), v = a.real(1);
  const auto pos = a.integer(2), atr = a.integer(3);
  if (!hz || !v || !pos || !atr || *v <= 0.0 || *v >= geo::two_pi) {
    return reply_rc(rc_ivparam, now);
  }
  if (motors_busy(now)) return reply_rc(rc_mot_busy, now);
  return position(now, {*hz, *v}, *atr);
}

engine_output instrument_engine::on_change_face(const geocom::request& r, sim_time now) {
  const args a(r);
  const auto pos = a.integer(0), atr = a.integer(1);
  if (!pos || !atr) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_mot_busy, now);
  pointing target = pointing_;
  to_face_two(target.hz, target.v);
  return position(now, target, *atr);
}

engine_output instrument_engine::on_fine_adjust(const geocom::request& r, sim_time now) {
  const args a(r);
  const auto hz = a.real(0), v = a.real(1);
  if (!hz || !v || *hz < 0.0 || *v < 0.0) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_mot_busy, now);
  if (lock_.locked) return reply_rc(rc_ok, now);
  const sim_time end = now + from_seconds(scene_.atr.fine_adjust_duration);
  const int rc = acquire(now, end, search_half(*hz), search_half(*v)).rc;
  return reply_rc(rc, end);
}

engine_output instrument_engine::on_search(const geocom::request& r, sim_time now) {
  const args a(r);
  const auto hz = a.real(0), v = a.real(1);
  if (!hz || !v || *hz < 0.0 || *v < 0.0) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_mot_busy, now);
  lose_lock(now);
  const double hz_half = search_half(*hz), v_half = search_half(*v);
  const double full = scene_.atr.search_duration;
  const auto candidates = all_in_window(now, pointing_, hz_half, v_half);
  if (candidates.empty() || !random_.chance(scene_.atr.success_probability)) {
    return reply_rc(rc_no_target, now + from_seconds(full));
  }
  // The spiral stops once the prism enters the ATR's field of view, half a field short of it
  // (a moving prism: where it is when the search ends).
  const std::size_t p = candidates.front();
  const pointing start = pointing_;
  point_at(p, now);
  const double reach = std::hypot(hz_half, v_half);
  const double first_sep = std::hypot(
      geo::angle_difference(start.hz, pointing_.hz) * std::sin(pointing_.v), start.v - pointing_.v);
  const sim_time end =
      now + from_seconds(full * std::clamp(first_sep / std::max(reach, 1e-9), 0.1, 1.0));
  point_at(p, end);
  const double dhz = geo::angle_difference(start.hz, pointing_.hz);
  const double dv = start.v - pointing_.v;
  const double sep = std::hypot(dhz * std::sin(pointing_.v), dv);
  const double keep = std::min(1.0, 0.5 * scene_.atr.fov / std::max(sep, 1e-12));
  pointing_.hz = geo::normalize_2pi(pointing_.hz + keep * dhz);
  pointing_.v += keep * dv;
  return reply_rc(rc_ok, end);
}

engine_output instrument_engine::on_lock_in(const geocom::request&, sim_time now) {
  if (!settings_.lock_user) return reply_rc(rc_not_enabled, now);
  if (motors_busy(now)) return reply_rc(rc_mot_busy, now);
  if (lock_.locked) return reply_rc(rc_ok, now);
  const sim_time end = now + from_seconds(scene_.atr.fine_adjust_duration);
  const auto got = acquire(now, end, 0.0, 0.0);
  if (got.prism) {
    lock_ = lock_track{true, *got.prism, end, std::nullopt};
  }
  return reply_rc(got.rc, end);
}

engine_output instrument_engine::on_set_user_atr_state(const geocom::request& r, sim_time now) {
  const auto on = args(r).flag(0);
  if (!on) return reply_rc(rc_ivparam, now);
  settings_.atr_user = *on;
  if (!*on) lose_lock(now);
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_set_user_lock_state(const geocom::request& r, sim_time now) {
  const auto on = args(r).flag(0);
  if (!on) return reply_rc(rc_ivparam, now);
  settings_.lock_user = *on;
  if (!*on) lose_lock(now);
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_get_user_lock_state(const geocom::request&, sim_time now) {
  return reply_with(geocom::make_reply(rc_ok, settings_.lock_user), now);
}

engine_output instrument_engine::on_set_search_area(const geocom::request& r, sim_time now) {
  const args a(r);
  const auto chz = a.real(0), cv = a.real(1), rhz = a.real(2), rv = a.real(3);
  const auto enabled = a.flag(4);
  if (!chz || !cv || !rhz || !rv || !enabled || *rhz < 0.0 || *rv < 0.0) {
    return reply_rc(rc_ivparam, now);
  }
  settings_.area_hz = geo::normalize_2pi(*chz);
  settings_.area_v = *cv;
  settings_.area_range_hz = *rhz;
  settings_.area_range_v = *rv;
  settings_.area_enabled = *enabled;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_ps_enable_range(const geocom::request& r, sim_time now) {
  const auto on = args(r).flag(0);
  if (!on) return reply_rc(rc_ivparam, now);
  settings_.ps_range_enabled = *on;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_ps_set_range(const geocom::request& r, sim_time now) {
  const args a(r);
  const auto lo = a.integer(0), hi = a.integer(1);
  if (!lo || !hi || *lo < 0 || *hi <= *lo) return reply_rc(rc_ivparam, now);
  settings_.ps_min = static_cast<double>(*lo);
  settings_.ps_max = static_cast<double>(*hi);
  return reply_rc(rc_ok, now);
}

int instrument_engine::power_search(sim_time now, const sweep& s, sim_time& send_at) {
  lose_lock(now);
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < truth_->prisms().size(); ++i) {
    const auto d = direction_to(i, now);
    double hz = d.hz, v = d.v;
    if (face_two()) to_face_two(hz, v);
    const double offset = geo::normalize_2pi(s.direction * (hz - s.from_hz));
    if (offset <= s.skip || offset > s.extent || std::abs(v - s.centre_v) > s.v_half) continue;
    if (settings_.ps_range_enabled && (d.slope < settings_.ps_min || d.slope > settings_.ps_max)) {
      continue;
    }
    if (!visible(i, now)) continue;
    order.emplace_back(offset, i);
  }
  std::sort(order.begin(), order.end());
  const double full = scene_.power_search.duration;
  for (const auto& [offset, i] : order) {
    if (!random_.chance(scene_.power_search.success_probability)) continue;
    send_at = now + from_seconds(full * offset / std::max(s.extent, 1e-9));
    point_at(i, send_at);
    return rc_ok;
  }
  send_at = now + from_seconds(full);
  return rc_no_target;
}

instrument_engine::sweep instrument_engine::window_sweep() const {
  sweep s;
  if (settings_.area_enabled) {
    const double half = 0.5 * settings_.area_range_hz;
    s.from_hz = settings_.area_hz - half;
    s.extent = std::min(2.0 * half, geo::two_pi);
    s.centre_v = settings_.area_v;
    s.v_half = 0.5 * settings_.area_range_v;
  } else {
    s.from_hz = pointing_.hz;
    s.extent = geo::two_pi;
    s.centre_v = pointing_.v;
    s.v_half = scene_.power_search.fov_v;
  }
  return s;
}

engine_output instrument_engine::on_ps_search_window(const geocom::request&, sim_time now) {
  if (motors_busy(now)) return reply_rc(rc_mot_busy, now);
  sim_time send_at{};
  const int rc = power_search(now, window_sweep(), send_at);
  return reply_rc(rc, send_at);
}

engine_output instrument_engine::on_ps_search_next(const geocom::request& r, sim_time now) {
  const args a(r);
  const auto dir = a.integer(0);
  if (!dir || (*dir != 1 && *dir != -1) || !a.flag(1)) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_mot_busy, now);
  sweep s = window_sweep();
  const int turn = static_cast<int>(*dir);
  if (settings_.area_enabled) {
    // From the pointing to the window's edge in that direction.
    const double edge = turn > 0 ? s.from_hz + s.extent : s.from_hz;
    s.extent = geo::normalize_2pi(turn * (edge - pointing_.hz));
  }
  s.from_hz = pointing_.hz;
  s.direction = turn;
  s.skip = hz_half_for(scene_.atr.fov, pointing_.v);
  sim_time send_at{};
  const int rc = power_search(now, s, send_at);
  return reply_rc(rc, send_at);
}

}  // namespace gyrorts::sim

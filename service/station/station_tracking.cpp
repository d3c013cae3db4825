// station_tracking.cpp: the measuring stage's jobs: search a target (prediction first), track it.
#include "service/station/station.hpp"

#include "drivers/instrument_error.hpp"
#include "geo/angles.hpp"
#include "geo/orientation.hpp"
#include "service/station/poll_grid.hpp"
#include "service/station/search_plan.hpp"

#include <boost/asio/redirect_error.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>

#include <algorithm>
#include <cmath>

namespace gyrorts::service {

namespace asio = boost::asio;

namespace {
// The tilt of the instrument's base (towards circle readings 0 and 90 deg) from the compensator's
// cross and length components read at circle reading `hz`.
std::pair<double, double> base_tilt(double cross, double length, double hz) {
  const double c = std::cos(hz), s = std::sin(hz);
  return {length * c - cross * s, length * s + cross * c};
}
}  // namespace

namespace {

double seconds_since_epoch(clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

}  // namespace

asio::awaitable<drivers::result<drivers::measurement>> station::search_and_measure(
    double hz, double v, double window, std::optional<std::pair<double, double>> range) {
  auto pointed = co_await instrument_->point_at(hz, v);
  if (!pointed) co_return pointed.error();
  const drivers::search_window w{0.5 * window, 0.5 * window};
  // A wide window with a distance band is swept by PowerSearch, a small one by the ATR search.
  auto searched = range ? co_await instrument_->power_search(w, range->first, range->second)
                        : co_await instrument_->search(w);
  if (!searched) co_return searched.error();
  const double fine = std::min(0.5 * window, geo::deg_to_rad(0.5));
  auto adjusted = co_await instrument_->fine_adjust({fine, fine});
  if (!adjusted) co_return adjusted.error();
  co_return co_await instrument_->measure();
}

// A reboot of the instrument (its clock went back) loses its settings and, as far as the station
// can know, its set-up: treated like a lost link, so it connects and sets up again.
bool station::instrument_restarted(std::uint64_t g) {
  if (instrument_->restarts() == instrument_restarts_) return false;
  instrument_->close();
  const std::string why = "the instrument restarted (its clock went back)";
  publish_fault(why);
  respond(g, station_event_kind::link_lost, why);
  return true;
}

asio::awaitable<void> station::search_target_job(std::uint64_t g) {
  const auto cat = items();
  const std::string id = current_target_id();
  const auto* listed = cat->target(id);
  if (!listed || !setup_) {
    ++target_failures_;
    respond(g, station_event_kind::not_found, listed ? "not set up" : "unknown target " + id);
    co_return;
  }
  // The corridor where the face is now (it follows the station's set-ups).
  const target_config moved = placed(*listed);
  const auto* target = &moved;
  const auto setup = *setup_;
  const auto sigma = sigma_for(nullptr);
  auto prism = co_await instrument_->set_prism_constant(target->prism_constant);
  if (!current(g)) co_return;
  if (!prism) {
    // Counted like a failed search, so that an instrument answering "busy" (rebooting, say) is
    // asked again with the automatic mode's backoff, not in a tight loop.
    ++target_failures_;
    fail_job(g, prism.error(), station_event_kind::not_found, "prism constant");
    co_return;
  }

  const bool reacquire = reacquiring_;
  reacquiring_ = false;
  search_inputs plan_in;
  plan_in.setup = setup;
  plan_in.instrument_height = config_.instrument_height;
  plan_in.target = target;
  plan_in.reduction = site_.reduction;
  plan_in.search_window = geo::deg_to_rad(config_.search_window_deg);
  plan_in.reacquire_window = geo::deg_to_rad(config_.reacquire_window_deg);
  plan_in.approx_tolerance = config_.approx_tolerance;
  if (const auto it = filters_.find(id); it != filters_.end()) plan_in.filter = &it->second;
  plan_in.now_s = seconds_since_epoch(clock::now());
  plan_in.power_search = caps_.power_search;
  auto attempts = plan_target_search(plan_in);
  // A PowerSearch stops at the first prism of its sweep: when that is not the target (a control
  // point further along the face, say), the rest of the window is swept on either side of it, at
  // most twice per search.
  int resweeps = 0;
  const double margin = geo::deg_to_rad(0.5);

  std::string last_reason = "nothing found";
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    const auto at = attempts[i];
    auto m = co_await search_and_measure(at.hz, at.v, at.window, at.range);
    if (!current(g) || instrument_restarted(g)) co_return;
    if (!m) {
      if (is_link_error(m.error())) {
        fail_job(g, m.error(), station_event_kind::not_found, "searching " + id);
        co_return;
      }
      last_reason = std::string(at.what) + ": " + m.error().message();
      continue;
    }
    if (!m->slope) {
      last_reason = std::string(at.what) + ": no distance";
      continue;
    }
    const geo::polar_observation obs{m->hz, m->v, *m->slope};
    const auto pf = geo::compute_fix(setup, obs, target->reflector_height, site_.reduction, sigma);
    auto v = validate_target(*target, pf.position, cat->control_points);
    const double off = geo::angle_difference(m->hz, at.hz);
    if (!v.valid && at.range && resweeps < 2 && std::abs(off) < 0.5 * at.window) {
      ++resweeps;
      for (const auto& [from, to] :
           {std::pair{-0.5 * at.window, off - margin}, std::pair{off + margin, 0.5 * at.window}})
        if (to - from > 2.0 * margin)
          attempts.push_back({geo::normalize_2pi(at.hz + 0.5 * (from + to)), at.v, to - from,
                              "corridor beside a prism refused", at.range});
    }
    if (v.valid || i + 1 == attempts.size()) {
      found_sight_ = obs;
      found_verdict_ = verdict{v.valid, std::string(at.what) + ": " + v.reason};
      respond(g, station_event_kind::found,
              id + (v.valid ? " found by " : " refused after ") + found_verdict_->reason);
      co_return;
    }
    last_reason = std::string(at.what) + ": " + v.reason;
  }
  ++target_failures_;
  respond(g, reacquire ? station_event_kind::gave_up : station_event_kind::not_found,
          id + ": " + last_reason);
}

asio::awaitable<void> station::track_job(std::uint64_t g) {
  const auto cat = items();
  const std::string id = current_target_id();
  const auto* target_ptr = cat->target(id);
  if (!target_ptr || !setup_) {
    respond(g, station_event_kind::lost, "nothing to track");
    co_return;
  }
  const target_config target = *target_ptr;
  const auto setup = *setup_;
  const auto sigma = sigma_for(nullptr);
  for (auto step : {0, 1, 2}) {
    drivers::result<void> r =
        step == 0   ? co_await instrument_->set_edm_mode(drivers::edm_mode::tracking_continuous)
        : step == 1 ? co_await instrument_->lock_in()
                    : co_await instrument_->start_tracking();
    if (!current(g)) co_return;
    if (!r) {
      reacquiring_ = true;
      fail_job(g, r.error(), station_event_kind::lost, "starting to track " + id);
      co_return;
    }
  }
  const poll_grid grid(config_.id, config_.rate_hz);
  std::optional<poll_grid::clock::time_point> slot;
  asio::steady_timer timer(strand_);
  int misses = 0;
  // The tilt the set-up was levelled at. A compensator reading comes with its circle reading, so
  // the tilt of the instrument's base is compared, whichever way the telescope turns; a levelling
  // device's reading (a few seconds of residual tilt) is compared component by component.
  const bool base_frame = level_ && level_->hz;
  std::optional<std::pair<double, double>> tilt_reference;
  if (level_)
    tilt_reference = base_frame
                         ? base_tilt(level_->cross_tilt_rad, level_->length_tilt_rad, *level_->hz)
                         : std::pair{level_->cross_tilt_rad, level_->length_tilt_rad};
  const double tilt_limit = geo::arcsec_to_rad(config_.tilt_jump_arcsec);
  std::optional<std::string> lost_reason;
  while (current(g) && !lost_reason) {
    const auto poll = grid.next(slot, std::chrono::steady_clock::now());
    slot = poll.slot;
    timer.expires_at(poll.at);
    boost::system::error_code ec;
    co_await timer.async_wait(asio::redirect_error(asio::use_awaitable, ec));
    if (!current(g)) co_return;
    auto m = co_await instrument_->measure();
    if (!current(g) || instrument_restarted(g)) co_return;
    if (!m) {
      if (is_link_error(m.error())) {
        fail_job(g, m.error(), station_event_kind::lost, "tracking " + id);
        co_return;
      }
      if (drivers::is_lost_prism(m.error()) || ++misses >= 3) {
        lost_reason = id + ": " + m.error().message();
        break;
      }
      continue;
    }
    const auto tilt = base_frame ? base_tilt(m->cross_incline, m->length_incline, m->hz)
                                 : std::pair{m->cross_incline, m->length_incline};
    if (!tilt_reference) tilt_reference = tilt;
    const double jump = base_frame ? std::hypot(tilt.first - tilt_reference->first,
                                                tilt.second - tilt_reference->second)
                                   : std::max(std::abs(tilt.first - tilt_reference->first),
                                              std::abs(tilt.second - tilt_reference->second));
    if (jump > tilt_limit) {
      moved_since_setup_ = true;
      forget_setup();
      char text[96];
      std::snprintf(text, sizeof text, "tilt jump of %.1f\": the support moved",
                    geo::rad_to_arcsec(jump));
      respond(g, station_event_kind::moved, text);
      co_return;
    }
    // Angles without a distance: the lock is gone (the prism is hidden, say, behind a support
    // leg) and the telescope reads where it last saw it. That is a miss like a failed reply.
    if (!m->slope) {
      if (++misses >= 3) {
        lost_reason = id + ": no distance in 3 measurements";
        break;
      }
      continue;
    }
    misses = 0;
    const geo::polar_observation obs{m->hz, m->v, *m->slope};
    publish_fix(*m, target,
                geo::compute_fix(setup, obs, target.reflector_height, site_.reduction, sigma));
    if (config_.track_duration.count() > 0 &&
        std::chrono::steady_clock::now() - tracking_since_ >= config_.track_duration) {
      co_await instrument_->stop_tracking();
      if (!current(g)) co_return;
      requested_target_.reset();
      ++target_index_;
      respond(g, station_event_kind::stop,
              "tracked " + id + " for " + std::to_string(config_.track_duration.count()) +
                  " s; next target " + current_target_id());
      co_return;
    }
  }
  if (!lost_reason || !current(g)) co_return;
  // The prism is gone: leave tracking mode (the instrument may have ended it itself, by a reboot
  // say), so that the searches measure their own distances; a failure here changes nothing.
  co_await instrument_->stop_tracking();
  if (!current(g)) co_return;
  reacquiring_ = true;
  respond(g, station_event_kind::lost, *lost_reason);
}

void station::publish_fix(const drivers::measurement& m, const target_config& target,
                          const geo::polar_fix& pf) {
  fix f;
  f.station = config_.id;
  f.target = target.id;
  f.setup_id = setup_id_;
  f.seq = next_seq_++;
  f.measured_at = m.measured_at;
  f.received_at = m.received_at;
  f.observation = {m.hz, m.v, m.slope.value_or(0.0)};
  f.position = pf.position;
  f.geodetic = site_.geodetic_of(pf.position);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      f.covariance[static_cast<std::size_t>(r * 3 + c)] = pf.covariance(r, c);
      f.observation_covariance[static_cast<std::size_t>(r * 3 + c)] =
          pf.observation_covariance(r, c);
    }
  f.setup = published_setup_;
  if (m.warning) f.quality |= quality_rc_warning;
  auto it = filters_.find(target.id);
  if (it == filters_.end()) {
    geo::kalman_params params;
    params.process_noise = config_.kalman_process_noise;
    it = filters_.emplace(target.id, geo::cv_kalman(params)).first;
  }
  const auto update =
      it->second.update(seconds_since_epoch(m.measured_at), pf.position, pf.observation_covariance);
  // The filter's R is this sight's own covariance: the set-up's error is common to every fix of a
  // set-up and would only loosen the gate.
  if (!update.accepted) f.quality |= quality_kalman_rejected;
  const auto& state = it->second.state();
  f.smoothed = state.position;
  f.velocity = {state.velocity.x(), state.velocity.y(), state.velocity.z()};
  {
    std::lock_guard lock(view_mutex_);
    view_.last_fix = f;
  }
  if (sinks_.on_fix) sinks_.on_fix(f);
}

}  // namespace gyrorts::service

// station_setup_jobs.cpp: the set-up stage's jobs: connect, level, orient, search and register.
#include "service/station/station.hpp"

#include "drivers/geocom/device_config.hpp"
#include "geo/angles.hpp"
#include "geo/orientation.hpp"
#include "service/station/capabilities.hpp"
#include "service/station/orientation_choice.hpp"
#include "service/station/search_plan.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace gyrorts::service {

namespace asio = boost::asio;

asio::awaitable<void> station::connect_job(std::uint64_t g) {
  auto backoff = std::chrono::milliseconds(250);
  bool reported = false;
  while (current(g)) {
    auto connected = co_await instrument_->connect();
    if (!current(g)) co_return;
    if (connected) {
      instrument_restarts_ = instrument_->restarts();
      auto who = co_await instrument_->identify();
      if (!current(g)) co_return;
      // An instrument that says it has no motors or no ATR cannot search or track: said, and
      // asked again later (the instrument may be exchanged).
      if (who && who->device_options) {
        if (const auto missing = geocom::missing_for_tracking(*who->device_options);
            !missing.empty()) {
          if (!reported)
            publish_fault("instrument " + who->name + " " + who->serial + " reports " + missing +
                          " (CSV_GetDeviceConfig): gyrorts needs a motorised total station with "
                          "ATR");
          reported = true;
          instrument_->close();
          co_await wait_for(backoff);
          backoff = std::min(backoff * 2, std::chrono::milliseconds(10000));
          continue;
        }
      }
      // What it has decides how the station levels, orients and searches: without knowing, it
      // connects again.
      auto probed = co_await instrument_->probe();
      if (!current(g)) co_return;
      if (probed) {
        caps_ = capabilities_in_use(config_, *probed);
        serial_ = who ? who->serial : std::string();
        instrument_name_ = who ? who->name : std::string();
        {
          std::lock_guard lock(view_mutex_);
          if (who) view_.instrument = *who;
          view_.capabilities = caps_;
        }
        respond(g, station_event_kind::connected,
                (who ? "instrument " + who->name + " " + who->serial : "instrument connected") +
                    "; " + describe_capabilities(config_, *probed, caps_));
        co_return;
      }
      connected = drivers::result<void>(probed.error());
      instrument_->close();
    }
    if (!reported) publish_fault("cannot connect: " + connected.error().message());
    reported = true;
    co_await wait_for(backoff);
    backoff = std::min(backoff * 2, std::chrono::milliseconds(10000));
  }
}

asio::awaitable<void> station::level_job(std::uint64_t g) {
  if (!caps_.levelling_device) {
    co_await compensator_job(g);
    co_return;
  }
  // After a support advance the compensator may take the new tilt as it is: the levelling device
  // runs only when the tilt is beyond the compensator's range.
  if (moved_since_setup_) {
    auto tilt = co_await instrument_->read_compensator();
    if (!current(g)) co_return;
    const double range = geo::arcsec_to_rad(config_.instrument.compensator_range_arcsec);
    if (tilt && tilt->level && std::hypot(tilt->cross_tilt_rad, tilt->length_tilt_rad) <= range) {
      level_ = *tilt;
      level_->compensator_range_rad = range;
      char text[160];
      std::snprintf(text, sizeof text,
                    "tilt %.1f\" x %.1f\" (compensator: within its range after the advance, no "
                    "levelling run)",
                    geo::rad_to_arcsec(tilt->cross_tilt_rad),
                    geo::rad_to_arcsec(tilt->length_tilt_rad));
      respond(g, station_event_kind::levelled, text);
      co_return;
    }
  }
  auto status = co_await instrument_->level();
  if (!current(g)) co_return;
  if (!status) {
    ++setup_failures_;
    fail_job(g, status.error(), station_event_kind::level_failed, "levelling");
    co_return;
  }
  if (!status->level) {
    ++setup_failures_;
    respond(g, station_event_kind::level_failed, "tilt outside the compensator's range");
    co_return;
  }
  level_ = *status;
  char text[96];
  std::snprintf(text, sizeof text, "tilt %.1f\" x %.1f\"",
                geo::rad_to_arcsec(status->cross_tilt_rad),
                geo::rad_to_arcsec(status->length_tilt_rad));
  respond(g, station_event_kind::levelled, text);
}

// Without a levelling device the instrument stands as it was set up by hand: the compensator
// reads the tilt, and a tilt beyond its range needs a person.
asio::awaitable<void> station::compensator_job(std::uint64_t g) {
  auto status = co_await instrument_->read_compensator();
  if (!current(g)) co_return;
  if (!status) {
    ++setup_failures_;
    fail_job(g, status.error(), station_event_kind::level_failed, "reading the compensator");
    co_return;
  }
  const double range = geo::arcsec_to_rad(config_.instrument.compensator_range_arcsec);
  char text[200];
  std::snprintf(text, sizeof text, "tilt %.1f\" x %.1f\"",
                geo::rad_to_arcsec(status->cross_tilt_rad),
                geo::rad_to_arcsec(status->length_tilt_rad));
  if (!status->level || std::hypot(status->cross_tilt_rad, status->length_tilt_rad) > range) {
    char more[160];
    std::snprintf(more, sizeof more,
                  " is outside the compensator's range of %.0f\": level the instrument by "
                  "hand, then send level",
                  config_.instrument.compensator_range_arcsec);
    respond(g, station_event_kind::gave_up, std::string(text) + more);
    co_return;
  }
  level_ = *status;
  level_->level = true;
  level_->compensator_range_rad = range;
  respond(g, station_event_kind::levelled, std::string(text) + " (compensator)");
}

asio::awaitable<void> station::orient_job(std::uint64_t g) {
  omega_estimate_.reset();
  orientation_inputs in;
  in.gyro = caps_.gyro;
  in.control_points = config_.control_points.size();
  in.policy = config_.resetup;
  in.north_seek_since_start = last_north_seek_.has_value();
  in.control_points_failed = std::exchange(gyro_fallback_, false);
  in.setups_without_gyro = setups_without_gyro_;
  if (last_north_seek_)
    in.hours_since_north_seek = std::chrono::duration<double, std::ratio<3600>>(
                                    std::chrono::steady_clock::now() - *last_north_seek_)
                                    .count();
  const auto choice = choose_orientation(in);
  orient_by_gyro_ = choice.by == orientation_by::gyro;
  if (!orient_by_gyro_) {
    omega_gyro_.reset();
    if (config_.control_points.size() < 2) {
      respond(g, station_event_kind::gave_up,
              "the instrument has no gyro, and a station without one orients from two control "
              "points or more: list them in stations[].control_points");
      co_return;
    }
    setup_failures_ = 0;
    respond(g, station_event_kind::oriented, choice.reason + " (free station)");
    co_return;
  }
  // Falling back from the control points: the gyro's set-up gets its own count of failures, and
  // keeps the control points registered so far.
  if (in.control_points_failed) control_point_failures_ = 0;
  auto seek = co_await instrument_->north_seek();
  if (!current(g)) co_return;
  if (!seek) {
    ++setup_failures_;
    fail_job(g, seek.error(), station_event_kind::orient_failed, "north seek");
    co_return;
  }
  last_north_seek_ = std::chrono::steady_clock::now();
  setups_without_gyro_ = 0;
  // The latest accepted calibration of this instrument, else the configured constant.
  const auto [constant, calibration] = gyro_constant_in_use();
  gyro_constant_used_ = constant;
  gyro_calibration_used_ = calibration;
  const double omega =
      geo::orientation_from_gyro(seek->hz, seek->gyro_azimuth, constant, site_.convergence);
  omega_gyro_ = omega;
  setup_failures_ = 0;
  char text[160];
  std::snprintf(text, sizeof text, "omega %.6f deg (convergence %.2f\", gyro constant %.2f\"%s)",
                geo::rad_to_deg(omega), geo::rad_to_arcsec(site_.convergence),
                geo::rad_to_arcsec(constant),
                calibration ? (", calibration " + std::to_string(calibration)).c_str() : "");
  respond(g, station_event_kind::oriented, std::string(text) + "; " + choice.reason);
}

std::pair<const control_point_config*, verdict> station::identify_control_point(
    const catalogue& cat, const geo::polar_observation& sight) const {
  const geo::grid_point approx{config_.approx_northing, config_.approx_easting,
                               config_.approx_height};
  const control_point_config* best = nullptr;
  verdict best_verdict{false, "no control point at that distance and zenith angle"};
  double best_error = 0.0;
  for (std::size_t k = next_control_point_; k < config_.control_points.size(); ++k) {
    const auto* cp = cat.control_point(config_.control_points[k]);
    if (!cp) continue;
    const geo::grid_point mark{cp->northing, cp->easting, cp->height};
    const double omega = geo::normalize_2pi(geo::grid_bearing(approx, mark) - sight.hz);
    auto v = validate_control_point(config_, *cp, omega, sight);
    if (!v.valid) {
      if (!best) best_verdict = v;
      continue;
    }
    const double error =
        std::abs(sight.slope * std::sin(sight.v) -
                 std::hypot(mark.northing - approx.northing, mark.easting - approx.easting));
    if (!best || !best_verdict.valid || error < best_error) {
      best = cp;
      best_verdict = v;
      best_error = error;
    }
  }
  return {best_verdict.valid ? best : nullptr, best_verdict};
}

void station::take_next(const std::string& id) {
  auto& ids = config_.control_points;
  const auto it =
      std::find(ids.begin() + static_cast<std::ptrdiff_t>(next_control_point_), ids.end(), id);
  if (it != ids.end())
    std::iter_swap(ids.begin() + static_cast<std::ptrdiff_t>(next_control_point_), it);
}

geo::sigma_model station::sigma_for(const control_point_config* cp) const {
  geo::sigma_model s;
  s.angle = geo::arcsec_to_rad(config_.instrument.angle_sigma_arcsec);
  s.distance_a = config_.instrument.distance_sigma_mm / 1000.0;
  s.distance_b_ppm = config_.instrument.distance_sigma_ppm;
  s.gyro = geo::arcsec_to_rad(config_.gyro_sigma_arcsec);
  if (cp) {
    s.control_point_horizontal = std::max(cp->sigma.northing, cp->sigma.easting);
    s.control_point_height = cp->sigma.height;
  }
  return s;
}

asio::awaitable<void> station::search_control_point_job(std::uint64_t g) {
  const auto cat = items();
  const auto& ids = config_.control_points;
  const std::string id = ids[next_control_point_ % ids.size()];
  const auto* cp = cat->control_point(id);
  if (!cp || (orient_by_gyro_ && !omega_gyro_)) {
    ++control_point_failures_;
    respond(g, station_event_kind::not_found,
            cp ? "not oriented" : "control point " + id + " is no longer configured");
    co_return;
  }
  auto prism = co_await instrument_->set_prism_constant(cp->prism_constant);
  if (!current(g)) co_return;
  if (!prism) {
    fail_job(g, prism.error(), station_event_kind::not_found, "prism constant");
    co_return;
  }
  control_point_search_inputs in;
  in.station = {config_.approx_northing, config_.approx_easting, config_.approx_height};
  in.instrument_height = config_.instrument_height;
  in.mark = {cp->northing, cp->easting, cp->height};
  in.reflector_height = cp->reflector_height;
  in.omega = omega_gyro_ ? omega_gyro_ : omega_estimate_;
  in.omega_uncertainty = omega_gyro_ ? 0.0 : omega_estimate_uncertainty_;
  in.omega_prior = omega_prior_;
  in.sweep_from = sweep_from_;
  in.search_window = geo::deg_to_rad(config_.search_window_deg);
  in.approx_tolerance = config_.approx_tolerance;
  in.distance_tolerance = config_.distance_tolerance;
  in.power_search = caps_.power_search;
  const auto attempts = plan_control_point_search(in);
  std::string last_reason = "nothing found";
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    const auto& at = attempts[i];
    auto m = co_await search_and_measure(at.hz, at.v, at.window, at.range);
    if (!current(g)) co_return;
    if (!m) {
      if (is_link_error(m.error())) {
        ++control_point_failures_;
        fail_job(g, m.error(), station_event_kind::not_found, "searching control point " + id);
        co_return;
      }
      last_reason = std::string(at.what) + ": " + m.error().message();
      continue;
    }
    if (!m->slope) {
      last_reason = std::string(at.what) + ": no distance";
      continue;
    }
    const geo::polar_observation sight{m->hz, m->v, *m->slope};
    // Without an orientation the sight gives one, and the prism may be any of the control points
    // not yet registered: it is the one whose distance and zenith angle it fits best.
    const control_point_config* seen = cp;
    verdict v;
    if (in.omega) {
      v = validate_control_point(config_, *cp, *in.omega, sight, in.omega_uncertainty);
    } else {
      const auto best = identify_control_point(*cat, sight);
      seen = best.first ? best.first : cp;
      v = best.second;
      if (best.first && best.first != cp) take_next(best.first->id);
    }
    if (v.valid || i + 1 == attempts.size()) {
      found_sight_ = sight;
      found_verdict_ = verdict{v.valid, std::string(at.what) + ": " + v.reason};
      if (!in.omega) sweep_from_ = geo::normalize_2pi(m->hz + 0.5 * at.window);
      respond(g, station_event_kind::found,
              "control point " + seen->id + (v.valid ? " valid: " : " refused: ") +
                  found_verdict_->reason);
      co_return;
    }
    last_reason = std::string(at.what) + ": " + v.reason;
  }
  ++control_point_failures_;
  if (!orient_by_gyro_ && sights_.size() == 1) {
    // Where the first control point's orientation points there is no second one: the first may
    // have been another prism at its distance. The sights start afresh, with a new sweep.
    sights_.clear();
    next_control_point_ = 0;
    omega_estimate_.reset();
    last_reason += "; starting the sights afresh";
  }
  respond(g, station_event_kind::not_found, "control point " + id + ": " + last_reason);
}

asio::awaitable<void> station::register_job(std::uint64_t g) {
  const auto cat = items();
  if (!register_now_) {
    const std::string id =
        config_.control_points[next_control_point_ % config_.control_points.size()];
    const auto* cp = cat->control_point(id);
    if (!cp || !found_sight_) {
      respond(g, station_event_kind::register_failed, "control point " + id + " not available");
      co_return;
    }
    // Its own prism constant: without an orientation the prism found may be another control
    // point than the one searched for.
    if (!orient_by_gyro_) {
      auto prism = co_await instrument_->set_prism_constant(cp->prism_constant);
      if (!current(g)) co_return;
      if (!prism) {
        fail_job(g, prism.error(), station_event_kind::register_failed, "prism constant");
        co_return;
      }
    }
    // Register the accepted point from the mean of three measurements.
    double hz_sum = 0.0, v_sum = 0.0, s_sum = 0.0;
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      auto m = co_await instrument_->measure();
      if (!current(g)) co_return;
      if (!m) {
        fail_job(g, m.error(), station_event_kind::register_failed, "measuring " + id);
        co_return;
      }
      if (!m->slope) continue;
      hz_sum += geo::angle_difference(m->hz, found_sight_->hz);
      v_sum += m->v;
      s_sum += *m->slope;
      ++n;
    }
    if (n == 0) {
      respond(g, station_event_kind::register_failed, "no distance to " + id);
      co_return;
    }
    geo::control_sight sight;
    sight.id = id;
    sight.control_point = {cp->northing, cp->easting, cp->height};
    sight.control_point_cov =
        Eigen::Vector3d(cp->sigma.northing * cp->sigma.northing,
                        cp->sigma.easting * cp->sigma.easting, cp->sigma.height * cp->sigma.height)
            .asDiagonal();
    sight.observation = {geo::normalize_2pi(found_sight_->hz + hz_sum / n), v_sum / n, s_sum / n};
    sight.reflector_height = cp->reflector_height;
    sights_.push_back(sight);
    ++next_control_point_;
    if (!orient_by_gyro_ && sights_.size() == 1) {
      // The first control point orients the search for the others, as well as the approximate
      // position allows.
      const geo::grid_point approx{config_.approx_northing, config_.approx_easting,
                                   config_.approx_height};
      const double horizontal =
          std::hypot(cp->northing - approx.northing, cp->easting - approx.easting);
      omega_estimate_ =
          geo::normalize_2pi(geo::grid_bearing(approx, sight.control_point) - sight.observation.hz);
      omega_estimate_uncertainty_ = std::atan2(config_.approx_tolerance, std::max(horizontal, 1.0));
    }
    // Without the gyro every set-up is a free station on all the station's control points.
    const bool more = (config_.setup_method == "free_station" || !orient_by_gyro_) &&
                      next_control_point_ < config_.control_points.size();
    if (more) {
      respond(g, station_event_kind::sight_registered,
              "control point " + id + " registered (" + std::to_string(sights_.size()) + " of " +
                  std::to_string(config_.control_points.size()) + ")");
      co_return;
    }
  }
  register_now_ = false;
  const auto* first_cp = cat->control_point(sights_.front().id);
  const auto sigma = sigma_for(first_cp);
  if (sights_.size() == 1 && omega_gyro_) {
    const auto& s = sights_.front();
    const auto setup = geo::backsight_setup(
        s.control_point, s.observation, config_.instrument_height, s.reflector_height, *omega_gyro_,
        site_.reduction, sigma, s.control_point_cov);
    finish_setup(setup, "backsight", "[]", 1.0, "ok");
    respond(g, station_event_kind::registered, "backsight on " + s.id);
    co_return;
  }
  geo::free_station_options options;
  options.gyro_omega = omega_gyro_;
  const auto solved =
      geo::solve_free_station(sights_, config_.instrument_height, site_.reduction, sigma, options);
  if (!solved) {
    // The sights do not determine a station (two control points on one mark, say): start the
    // set-up's sights afresh, so that the next attempt does not solve the same ones again.
    ++control_point_failures_;
    sights_.clear();
    next_control_point_ = 0;
    respond(g, station_event_kind::register_failed,
            "free station refused: " + solved.error().message());
    co_return;
  }
  const auto& solution = *solved;
  nlohmann::json residuals = nlohmann::json::array();
  for (const auto& r : solution.residuals)
    residuals.push_back({{"id", r.id},
                         {"hz_arcsec", geo::rad_to_arcsec(r.hz)},
                         {"distance", r.distance},
                         {"height", r.height},
                         {"normalised", {r.w_hz, r.w_distance, r.w_height}}});
  if (solution.suspect) {
    ++control_point_failures_;
    sights_.clear();
    next_control_point_ = 0;
    respond(g, station_event_kind::register_failed,
            "free station refused: control point " + *solution.suspect + " fails the blunder test");
    co_return;
  }
  // The method says where the orientation came from: the control points alone, or with the
  // gyro's omega as one more observation.
  finish_setup(solution.setup, omega_gyro_ ? "free_station_gyro" : "free_station", residuals.dump(),
               solution.sigma0, "ok");
  respond(g, station_event_kind::registered,
          "free station on " + std::to_string(sights_.size()) + " control points" +
              (omega_gyro_ ? " with the gyro's omega" : ", no north seek") + ", sigma0 " +
              std::to_string(solution.sigma0));
}

void station::finish_setup(const geo::station_setup& setup, std::string method,
                           std::string residuals, double sigma0, std::string quality) {
  setup_ = setup;
  published_setup_ = std::make_shared<const geo::station_setup>(setup);
  if (!omega_gyro_) ++setups_without_gyro_;
  omega_prior_ = setup.omega;  // where the next set-up without a gyro looks first
  sweep_from_.reset();
  control_point_failures_ = 0;
  // The next set-up (after a support advance) starts from this station, not the configured guess.
  config_.approx_northing = setup.station.northing;
  config_.approx_easting = setup.station.easting;
  config_.approx_height = setup.station.height;
  // Set-up ids: increasing per station across restarts (milliseconds of the set-up epoch).
  const auto now_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(clock::now().time_since_epoch())
          .count();
  setup_id_ = std::max<std::int64_t>(next_setup_id_, now_ms);
  next_setup_id_ = setup_id_ + 1;
  setup_record record;
  record.id = setup_id_;
  record.station = config_.id;
  record.t = clock::now();
  record.northing = setup.station.northing;
  record.easting = setup.station.easting;
  record.height = setup.station.height;
  record.omega = setup.omega;
  record.convergence = site_.convergence;
  // The constant the orientation used (without a gyro: none was, the configured one is kept).
  const bool gyro_used = caps_.gyro && omega_gyro_;
  record.gyro_constant =
      gyro_used ? gyro_constant_used_ : geo::arcsec_to_rad(config_.gyro_constant_arcsec);
  record.control_points_version = items()->control_points_version;
  record.gyro_calibration = gyro_used ? gyro_calibration_used_ : 0;  // 0: the configured constant
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      record.covariance[static_cast<std::size_t>(r * 4 + c)] = setup.covariance(r, c);
  record.method = std::move(method);
  record.residuals_json = std::move(residuals);
  record.sigma0 = sigma0;
  record.quality = std::move(quality);
  record.face_json = face_at_setup(record);
  {
    std::lock_guard lock(view_mutex_);
    view_.setup = record;
  }
  if (sinks_.on_setup) sinks_.on_setup(record);
}

}  // namespace gyrorts::service

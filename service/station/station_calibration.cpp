// station_calibration.cpp: the gyro calibration workflow: north seeks on a set-up from control
// points, the constant from them (service/records/gyro_calibration), stored before it is done.
#include "service/station/station.hpp"

#include "geo/angles.hpp"

#include <boost/asio/bind_executor.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/use_awaitable.hpp>

#include <cmath>
#include <cstdio>
#include <utility>

namespace gyrorts::service {

namespace asio = boost::asio;

std::pair<double, std::int64_t> station::gyro_constant_in_use() const {
  if (sinks_.accepted_constant && !serial_.empty())
    if (const auto accepted = sinks_.accepted_constant(serial_))
      return {accepted->constant, accepted->calibration};
  return {geo::arcsec_to_rad(config_.gyro_constant_arcsec), 0};
}

// The station's orientation from its control points alone (the set-up's sights adjusted again
// without the gyro's omega, which would otherwise pull it towards the constant being determined),
// its sigma, and the convergence at the adjusted station.
result<records::calibration_station> station::calibration_station_now() const {
  if (!setup_ || sights_.size() < 2)
    return failure(errc::invalid_in_state,
                   "station " + config_.id +
                       " is not oriented from control points: a gyro calibration needs a set-up "
                       "by free station on two control points or more (setup_method "
                       "\"free_station\")");
  geo::free_station_options options;  // no gyro omega
  const auto solved =
      geo::solve_free_station(sights_, config_.instrument_height, site_.reduction,
                              sigma_for(items()->control_point(sights_.front().id)), options);
  if (!solved)
    return failure(errc::invalid_in_state, "station " + config_.id +
                                               ": the control points alone give no orientation (" +
                                               solved.error().message() + ")");
  records::calibration_station at;
  at.omega = solved->setup.omega;
  at.sigma_omega = std::sqrt(std::max(solved->setup.covariance(3, 3), 0.0));
  // The convergence at the adjusted station: the configured position's, changed by as much as
  // the grid's convergence changes between the two (metres apart: well under 0.1").
  at.convergence = site_.convergence;
  try {
    const auto convergence_at = [&](double northing, double easting) {
      const auto g = site_.grid.inverse(northing, easting);
      return site_.grid.factors(g.lat_deg, g.lon_deg).convergence;
    };
    const auto& p = solved->setup.station;
    const double change = convergence_at(p.northing, p.easting) -
                          convergence_at(convergence_point_.first, convergence_point_.second);
    if (std::isfinite(change)) at.convergence += change;
  } catch (const std::exception&) {
    // Outside the projection's domain: the convergence at the configured position stands.
  }
  at.fallback_sigma = geo::arcsec_to_rad(config_.gyro_sigma_arcsec);
  return at;
}

asio::awaitable<result<std::string>> station::start_gyro_calibration(int runs, std::string role,
                                                                     std::string actor) {
  co_await asio::dispatch(asio::bind_executor(strand_, asio::use_awaitable));
  if (runs < records::min_calibration_runs || runs > records::max_calibration_runs)
    co_return failure(errc::invalid_value, "runs must be an integer from " +
                                               std::to_string(records::min_calibration_runs) +
                                               " to " +
                                               std::to_string(records::max_calibration_runs));
  if (!sinks_.store_calibration)
    co_return failure(errc::db_unavailable,
                      "no database configured: a gyro calibration would not be stored");
  if (!next_state(state_, station_event_kind::calibrate_gyro))
    co_return failure(errc::invalid_in_state,
                      "station " + config_.id + " is in state " + std::string(to_string(state_)) +
                          ": a gyro calibration starts from set_up, tracking or target_lost");
  if (!caps_.gyro)
    co_return failure(errc::invalid_in_state,
                      "station " + config_.id + ": the instrument has no gyro to calibrate");
  if (serial_.empty())
    co_return failure(errc::invalid_in_state,
                      "station " + config_.id +
                          ": the instrument reports no serial number, to which a calibration "
                          "would belong");
  auto at = calibration_station_now();
  if (!at) co_return at.error();
  calibration_at_ = *at;
  calibration_runs_ = runs;
  calibration_by_ = actor.empty() ? "unnamed token" : actor;
  resume_target_.reset();
  if (state_ == station_state::tracking || state_ == station_state::target_lost)
    resume_target_ = current_target_id();
  const auto applied =
      apply_instruction(station_event_kind::calibrate_gyro, std::nullopt, role, actor);
  if (!applied) co_return applied.error();
  co_return std::string(to_string(*applied));
}

asio::awaitable<void> station::calibrate_job(std::uint64_t g) {
  const int n = calibration_runs_;
  calibration_open_ = true;
  calibration_done_ = 0;
  {
    calibration_progress p;
    p.runs = n;
    p.by = calibration_by_;
    p.started = clock::now();
    std::lock_guard lock(view_mutex_);
    view_.calibration = p;
  }
  std::vector<records::north_seek_run> runs;
  for (int i = 0; i < n; ++i) {
    auto seek = co_await instrument_->north_seek();
    // Left meanwhile (stop, reset, moved, a link loss): enter() said that nothing is stored.
    if (!current(g)) co_return;
    if (!seek) {
      fail_job(g, seek.error(), station_event_kind::calibration_failed,
               "north seek " + std::to_string(i + 1) + " of " + std::to_string(n));
      resume_after_calibration();
      co_return;
    }
    if (instrument_restarted(g)) co_return;
    runs.push_back({seek->hz, seek->gyro_azimuth, seek->sigma});
    calibration_done_ = static_cast<int>(runs.size());
    std::lock_guard lock(view_mutex_);
    if (view_.calibration) view_.calibration->done = calibration_done_;
  }
  records::gyro_calibration_record record;
  record.station = config_.id;
  record.serial = serial_;
  record.instrument_name = instrument_name_;
  record.t = clock::now();
  record.by = calibration_by_;
  record.northing = setup_ ? setup_->station.northing : config_.approx_northing;
  record.easting = setup_ ? setup_->station.easting : config_.approx_easting;
  record.height = setup_ ? setup_->station.height : config_.approx_height;
  record.setup = setup_id_;
  record.at = calibration_at_;
  record.result = records::calibrate_gyro(calibration_at_, runs);
  // Stored before it is reported done; the station stays in calibrating_gyro meanwhile. The runs
  // are complete: from here it is stored or refused by the store, whatever the state does.
  calibration_open_ = false;
  auto stored = co_await sinks_.store_calibration(record);
  if (!stored && running_)
    publish_fault("gyro calibration of " + std::to_string(n) +
                  " runs not stored, nothing kept: " + stored.error().message);
  if (!current(g)) co_return;
  if (!stored) {
    respond(g, station_event_kind::calibration_failed,
            "the calibration could not be stored: " + stored.error().message);
  } else {
    const auto& r = stored->result;
    char text[200];
    std::snprintf(text, sizeof text,
                  "gyro calibration %lld: constant %.2f\" +- %.2f\" (mean of %d runs), outlier "
                  "test %s",
                  static_cast<long long>(stored->id), geo::rad_to_arcsec(r.gyro_constant),
                  geo::rad_to_arcsec(r.sigma_mean), n, r.passed() ? "passed" : "failed");
    respond(g, station_event_kind::calibrated, text);
  }
  resume_after_calibration();
}

// Back to what it was doing: the automatic mode searches the target from set_up by itself; in
// manual mode the station searches the target it tracked before (a prism found waits for accept).
void station::resume_after_calibration() {
  const auto target = std::exchange(resume_target_, std::nullopt);
  if (!target || automatic_ || state_ != station_state::set_up) return;
  auto applied = apply_instruction(station_event_kind::search_target, target, "auto", "");
  if (!applied) publish_fault("after the gyro calibration: " + applied.error().message);
}

}  // namespace gyrorts::service

// station.cpp: the station core: instructions, transitions, events, and the automatic mode.
#include "service/station/station.hpp"

#include "drivers/instrument_error.hpp"
#include "drivers/use_tuple.hpp"
#include "geo/angles.hpp"
#include "service/station/automatic_mode.hpp"

#include <boost/asio/bind_cancellation_slot.hpp>
#include <boost/asio/bind_executor.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/redirect_error.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>

#include <algorithm>
#include <iostream>
#include <utility>

namespace gyrorts::service {

namespace asio = boost::asio;

namespace {
const std::string no_target_note =
    "no target to search: the configuration lists none for this station (stations[].targets); "
    "give one with the instruction search_target and a target id";
}  // namespace

const control_point_config* catalogue::control_point(std::string_view id) const {
  for (const auto& cp : control_points)
    if (cp.id == id) return &cp;
  return nullptr;
}

const target_config* catalogue::target(std::string_view id) const {
  for (const auto& t : targets)
    if (t.id == id) return &t;
  return nullptr;
}

site_model site_model::make(const site_config& site, const station_config& station) {
  site_model m{geo::crs::of_site(site.crs, site.lat_deg, site.lon_deg), {}, 0.0};
  const auto at = m.grid.inverse(station.approx_northing, station.approx_easting);
  const auto factors = m.grid.factors(at.lat_deg, at.lon_deg);
  m.reduction.refraction_k = site.refraction_k;
  m.reduction.earth_radius = site.earth_radius;
  m.reduction.mean_height = site.mean_height;
  m.reduction.grid_scale = factors.scale_factor;
  m.convergence = factors.convergence;
  m.geoid_separation = site.geoid_separation;
  return m;
}

geodetic_position site_model::geodetic_of(const geo::grid_point& p) const {
  geodetic_position out;
  try {
    const auto g = grid.inverse(p.northing, p.easting);
    out.latitude = g.lat_deg;
    out.longitude = g.lon_deg;
    out.ellipsoidal_height = p.height + geoid_separation;
  } catch (const std::invalid_argument&) {
    // Outside the projection's domain: no geodetic position (NaN), the grid one stands.
  }
  return out;
}

station::station(strand_type strand, station_config config, site_model site,
                 std::shared_ptr<const catalogue> items,
                 std::unique_ptr<drivers::instrument> instrument, station_sinks sinks,
                 std::int64_t next_seq, std::int64_t next_setup_id,
                 std::optional<setup_record> restored)
    : strand_(std::move(strand)),
      config_(std::move(config)),
      site_(std::move(site)),
      instrument_(std::move(instrument)),
      sinks_(std::move(sinks)),
      automatic_(config_.automatic),
      next_seq_(next_seq),
      next_setup_id_(next_setup_id),
      jobs_done_(strand_),
      items_(std::move(items)) {
  if (restored) restore(*restored);
  update_view();
}

void station::start() {
  asio::dispatch(strand_, [self = shared_from_this()] { self->on_entered(); });
}

asio::awaitable<void> station::shutdown() {
  co_await asio::dispatch(asio::bind_executor(strand_, asio::use_awaitable));
  running_ = false;
  ++generation_;
  // Each job's current operation (an instrument request, a search, a wait) ends now with
  // operation_aborted, and the job with it; the closed link ends any that ignores cancellation.
  for (auto& job : jobs_) job.emit(asio::cancellation_type::terminal);
  instrument_->close();
  if (jobs_.empty()) co_return;
  // Woken by the last job's end (which cancels the wait); the bound is for a job stuck in
  // something that neither cancellation nor the closed link ends.
  jobs_done_.expires_after(std::chrono::seconds(2));
  co_await jobs_done_.async_wait(drivers::use_tuple);
}

std::shared_ptr<const catalogue> station::items() const {
  std::lock_guard lock(view_mutex_);
  return items_;
}

station_view_data station::view() const {
  std::lock_guard lock(view_mutex_);
  return view_;
}

void station::update_view() {
  std::lock_guard lock(view_mutex_);
  view_.state = state_;
  view_.automatic = automatic_;
  view_.target = current_target_id();
  view_.attention = waits_without_target() ? no_target_note : std::string();
  if (state_ != station_state::calibrating_gyro) view_.calibration.reset();
}

bool station::waits_without_target() const {
  return state_ == station_state::set_up && automatic_ && current_target_id().empty();
}

std::string station::current_target_id() const {
  if (requested_target_) return *requested_target_;
  if (config_.targets.empty()) return {};
  return config_.targets[target_index_ % config_.targets.size()];
}

asio::awaitable<result<std::string>> station::command(std::string name,
                                                      std::optional<std::string> target,
                                                      std::string role, std::string actor) {
  co_await asio::dispatch(asio::bind_executor(strand_, asio::use_awaitable));
  const auto reply = [this]() -> result<std::string> {
    return std::string(to_string(state_));
  };
  if (name == "auto" || name == "manual") {
    automatic_ = name == "auto";
    if (sinks_.on_event)
      sinks_.on_event({station_event::kind::command, config_.id, clock::now(),
                       std::string(to_string(state_)), std::string(to_string(state_)),
                       "automatic mode " + std::string(automatic_ ? "on" : "off"), role});
    update_view();
    if (automatic_) decide();
    co_return reply();
  }
  const auto event = parse_instruction(name);
  if (!event) co_return failure(errc::invalid_value, "unknown command \"" + name + "\"");
  // Where the table takes it, it takes a number of runs, which an instruction does not carry.
  if (*event == station_event_kind::calibrate_gyro && next_state(state_, *event))
    co_return failure(errc::invalid_value,
                      "a gyro calibration takes a number of runs: POST /api/v1/stations/" +
                          config_.id + "/gyro_calibrations {\"runs\": N}");
  auto applied = apply_instruction(*event, target, role, actor);
  if (!applied) co_return applied.error();
  co_return reply();
}

result<station_state> station::apply_instruction(station_event_kind event,
                                                 const std::optional<std::string>& target,
                                                 const std::string& role,
                                                 const std::string& actor) {
  const auto next = next_state(state_, event);
  if (!next)
    return failure(errc::invalid_in_state,
                   "station " + config_.id + " is in state " + std::string(to_string(state_)) +
                       ": \"" + std::string(to_string(event)) + "\" is not valid there");
  const auto cat = items();
  if (event == station_event_kind::search_target) {
    const std::string id = target ? *target : current_target_id();
    if (id.empty()) return failure(errc::invalid_value, "no target given and none configured");
    if (!cat->target(id)) return failure(errc::unknown_target, "unknown target \"" + id + "\"");
    requested_target_ = id;
  } else if (target) {
    return failure(errc::invalid_value, "\"target\" is only taken by search_target");
  }
  if ((event == station_event_kind::accept || event == station_event_kind::track) &&
      (!found_verdict_ || !found_verdict_->valid)) {
    return failure(
        errc::invalid_value,
        "the prism found is not " +
            std::string(state_ == station_state::control_point_found ? "a valid control point"
                                                                     : "the target asked for") +
            ": " + (found_verdict_ ? found_verdict_->reason : "nothing measured"));
  }
  if (event == station_event_kind::register_setup && sights_.empty())
    return failure(errc::invalid_value, "no control point has been registered yet");
  register_now_ = event == station_event_kind::register_setup;

  if (event == station_event_kind::refuse) {
    if (state_ == station_state::control_point_found) {
      ++control_point_failures_;
    } else {
      ++target_failures_;
    }
  }
  if (event == station_event_kind::accept && state_ == station_state::target_found)
    target_failures_ = 0;
  if (event == station_event_kind::moved) moved_since_setup_ = true;
  // Orienting again while waiting for a control point: the control points did not suffice
  // without the gyro (or an operator asks for the gyro), so the north seek runs.
  if (event == station_event_kind::orient && state_ == station_state::ready_for_control_point)
    gyro_fallback_ = true;
  if (event == station_event_kind::moved || event == station_event_kind::reset) forget_setup();
  if (event == station_event_kind::reset) {
    control_point_failures_ = 0;
    target_failures_ = 0;
  }
  if (sinks_.on_event)
    sinks_.on_event({station_event::kind::command, config_.id, clock::now(),
                     std::string(to_string(state_)), std::string(to_string(*next)),
                     std::string(to_string(event)) + (actor.empty() ? "" : " by " + actor), role});
  enter(*next, std::string(to_string(event)) + " (" + role + ")");
  return *next;
}

void station::respond(std::uint64_t generation, station_event_kind event, std::string reason) {
  if (!current(generation)) return;
  const auto next = next_state(state_, event);
  if (!next) {
    publish_fault("response " + std::string(to_string(event)) + " not valid in " +
                  std::string(to_string(state_)) + ": " + reason);
    return;
  }
  enter(*next, std::string(to_string(event)) + ": " + reason);
}

void station::enter(station_state next, std::string reason) {
  const auto from = state_;
  state_ = next;
  ++generation_;
  if (next != station_state::control_point_found && next != station_state::target_found)
    found_verdict_.reset();
  if (next == station_state::tracking) tracking_since_ = std::chrono::steady_clock::now();
  update_view();
  if (sinks_.on_event)
    sinks_.on_event({station_event::kind::state_change, config_.id, clock::now(),
                     std::string(to_string(from)), std::string(to_string(next)), reason, ""});
  if (from == station_state::calibrating_gyro && std::exchange(calibration_open_, false))
    publish_fault("gyro calibration abandoned after " + std::to_string(calibration_done_) + " of " +
                  std::to_string(calibration_runs_) + " runs, nothing stored: " + reason);
  on_entered();
}

void station::forget_setup() {
  setup_.reset();
  published_setup_.reset();
  sights_.clear();
  next_control_point_ = 0;
  omega_gyro_.reset();
  reacquiring_ = false;
  std::lock_guard lock(view_mutex_);
  view_.setup.reset();
}

void station::publish_fault(std::string reason) {
  if (sinks_.on_event)
    sinks_.on_event({station_event::kind::fault, config_.id, clock::now(),
                     std::string(to_string(state_)), std::string(to_string(state_)),
                     std::move(reason), ""});
}

void station::spawn(awaitable job) {
  const auto signal = jobs_.emplace(jobs_.end());
  asio::co_spawn(strand_, std::move(job),
                 asio::bind_cancellation_slot(
                     signal->slot(), [self = shared_from_this(), signal](std::exception_ptr e) {
                       self->jobs_.erase(signal);
                       if (self->jobs_.empty() && !self->running_) self->jobs_done_.cancel();
                       // A job cancelled by shutdown ends with operation_aborted: that is no fault.
                       if (!e || !self->running_) return;
                       try {
                         std::rethrow_exception(e);
                       } catch (const std::exception& ex) {
                         self->publish_fault(std::string("job failed: ") + ex.what());
                       }
                     }));
}

void station::on_entered() {
  if (!running_) return;
  const auto g = generation_;
  switch (state_) {
    case station_state::disconnected:
      spawn(connect_job(g));
      return;
    case station_state::levelling:
      // Levelling begins a set-up afresh (also after a link loss or a reboot): sights of the
      // previous one must not be solved together with the new ones.
      sights_.clear();
      next_control_point_ = 0;
      spawn(level_job(g));
      return;
    case station_state::orienting:
      spawn(orient_job(g));
      return;
    case station_state::searching_control_point:
      spawn(search_control_point_job(g));
      return;
    case station_state::registering_control_point:
      spawn(register_job(g));
      return;
    case station_state::searching_target:
      spawn(search_target_job(g));
      return;
    case station_state::tracking:
      spawn(track_job(g));
      return;
    case station_state::calibrating_gyro:
      spawn(calibrate_job(g));
      return;
    default:
      // A state that waits for an instruction.
      if (waits_without_target() && !said_no_target_) {
        // The automatic mode has nothing to do here; say why once, not at every set-up.
        said_no_target_ = true;
        publish_fault(no_target_note);
      }
      decide();
      if (config_.link_check.count() > 0) spawn(link_watch_job(g));
  }
}

// While the station waits nothing else talks to the instrument: without a question now and then,
// a cut cable would show only at the next instruction. An answer of any kind (an error code too)
// means the link is there; a link failure or a restart is taken as in any job.
asio::awaitable<void> station::link_watch_job(std::uint64_t g) {
  while (current(g)) {
    co_await wait_for(config_.link_check);
    if (!current(g)) co_return;
    auto status = co_await instrument_->lock_status();
    if (!current(g)) co_return;
    if (!status && is_link_error(status.error())) {
      fail_job(g, status.error(), station_event_kind::link_lost, "link check");
      co_return;
    }
    if (instrument_restarted(g)) co_return;
  }
}

bool station::is_link_error(const boost::system::error_code& ec) const {
  return drivers::is_link_failure(ec) || !instrument_->is_connected();
}

void station::fail_job(std::uint64_t generation, const boost::system::error_code& ec,
                       station_event_kind on_other, std::string what) {
  if (!current(generation)) return;
  if (is_link_error(ec)) {
    instrument_->close();
    publish_fault(what + ": " + ec.message());
    respond(generation, station_event_kind::link_lost, what + ": " + ec.message());
    return;
  }
  respond(generation, on_other, what + ": " + ec.message());
}

// The automatic mode: in each waiting state, the instruction an operator would give.
void station::decide() {
  if (!automatic_ || !running_) return;
  const auto g = generation_;
  automatic_inputs in;
  in.state = state_;
  in.setup_failures = setup_failures_;
  in.control_point_failures = control_point_failures_;
  in.max_control_point_failures = config_.max_control_point_failures;
  in.free_station = config_.setup_method == "free_station" || !orient_by_gyro_;
  in.gyro_fallback = caps_.gyro && !orient_by_gyro_;
  in.control_points = static_cast<int>(config_.control_points.size());
  in.every_control_point_tried = next_control_point_ >= config_.control_points.size();
  in.has_sights = !sights_.empty();
  in.found_is_valid = found_verdict_ && found_verdict_->valid;
  in.has_target = !config_.targets.empty() || requested_target_.has_value();
  in.target_failures = target_failures_;
  const auto step = automatic_choice(in);
  if (!step) return;
  spawn([](std::shared_ptr<station> self, std::uint64_t generation, station_event_kind event,
           std::chrono::milliseconds wait) -> awaitable {
    if (wait.count() > 0) co_await self->wait_for(wait);
    if (!self->current(generation) || !self->automatic_) co_return;
    if (event == station_event_kind::gave_up) {
      self->respond(generation, event,
                    std::to_string(self->control_point_failures_) + " control point failures");
      co_return;
    }
    auto applied = self->apply_instruction(event, std::nullopt, "auto", "");
    if (!applied) self->publish_fault("automatic mode: " + applied.error().message);
  }(shared_from_this(), g, step->instruction, step->delay));
}

asio::awaitable<void> station::wait_for(std::chrono::steady_clock::duration d) {
  asio::steady_timer timer(strand_);
  timer.expires_after(d);
  boost::system::error_code ec;
  co_await timer.async_wait(asio::redirect_error(asio::use_awaitable, ec));
}

}  // namespace gyrorts::service

// geocom_instrument.cpp: the instrument operations as sequences of typed GeoCOM RPCs.
#include "drivers/geocom/geocom_instrument.hpp"

#include "drivers/geocom/rpc_aut.hpp"
#include "drivers/geocom/rpc_bap_mot.hpp"
#include "drivers/geocom/rpc_com.hpp"
#include "drivers/geocom/rpc_tmc.hpp"
#include "drivers/geocom/rpc_vendor.hpp"
#include "drivers/use_tuple.hpp"

#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>

#include <cmath>
#include <utility>

namespace gyrorts::geocom {
namespace asio = boost::asio;
using std::chrono::steady_clock;

namespace {
// AUT_PS_SetRange's limits (TPS1200 and later): the far limit at least 10 m beyond the near one,
// at most 400 m.
constexpr std::int64_t ps_min_band_m = 10;
constexpr std::int64_t ps_max_range_m = 400;
// Without TMC_GetFullMeas, while tracking: the tilt with every this many measurements.
constexpr std::uint64_t incline_every = 10;
// Without a lock, the half-width of the sight before each measurement (AUT_FineAdjust's search
// range, rad): 0.01 rad, 1.5 m at 150 m, wider than the shearer moves between two measurements.
constexpr double sight_half_width = 0.01;

edm_mode_code edm_code(drivers::edm_mode mode) {
  switch (mode) {
    case drivers::edm_mode::single_standard:
      return edm_mode_code::single_standard;
    case drivers::edm_mode::single_fast:
      return edm_mode_code::single_fast;
    case drivers::edm_mode::tracking_continuous:
      return edm_mode_code::cont_dynamic;
  }
  return edm_mode_code::single_standard;
}
}  // namespace

geocom_instrument::geocom_instrument(asio::any_io_executor executor, config settings)
    : client_(std::move(executor), std::move(settings)), times_(client_.settings().latency) {}

template <class Parser>
auto geocom_instrument::typed(request message, std::chrono::milliseconds timeout, Parser parse)
    -> asio::awaitable<decltype(parse(std::declval<const reply&>()))> {
  using out = decltype(parse(std::declval<const reply&>()));
  if (!settled()) {
    if (auto r = co_await settle(); !r) co_return out(boost::system::in_place_error, r.error());
  }
  auto answered = co_await client_.call(std::move(message), timeout);
  if (!answered) co_return out(boost::system::in_place_error, answered.error());
  co_return parse(answered->message);
}

asio::awaitable<result<void>> geocom_instrument::simple(request message,
                                                        std::chrono::milliseconds timeout) {
  auto r = co_await typed(std::move(message), timeout, parse_rc_only);
  if (!r) co_return r.error();
  co_return result<void>{};
}

asio::awaitable<void> geocom_instrument::pause(std::chrono::milliseconds delay) {
  asio::steady_timer timer(client_.get_executor(), delay);
  co_await timer.async_wait(drivers::use_tuple);
}

asio::awaitable<result<void>> geocom_instrument::connect() {
  auto opened = co_await client_.reconnect();
  if (!opened) co_return opened;
  tracking_ = false;
  times_.reset();
  full_meas_ = true;  // another instrument may answer now: ask it again
  simple_measurements_ = 0;
  co_return co_await apply_settings();
}

bool geocom_instrument::settled() const noexcept {
  return applying_ || (client_.is_open() &&
                       settings_sent_for_ == std::pair{client_.links_opened(), times_.restarts()});
}

asio::awaitable<result<void>> geocom_instrument::settle() {
  if (applying_) co_return result<void>{};  // the settings' own requests
  if (!client_.is_open()) {
    if (client_.settings().reconnect_attempts <= 0) {
      co_return make_error_code(client_errc::not_connected);
    }
    auto opened = co_await client_.reconnect();
    if (!opened) co_return opened;
    tracking_ = false;  // a new link: whatever tracking ran on the old one is not known
  }
  if (settings_sent_for_ == std::pair{client_.links_opened(), times_.restarts()}) {
    co_return result<void>{};
  }
  co_return co_await apply_settings();
}

asio::awaitable<result<void>> geocom_instrument::apply_settings() {
  applying_ = true;
  struct lowered_when_done {
    bool& flag;
    ~lowered_when_done() { flag = false; }
  } done{applying_};
  const auto& cfg = client_.settings();
  const auto t = cfg.timeout.normal;
  if (cfg.double_precision >= 0) {
    if (auto r = co_await simple(com_set_double_precision_request(cfg.double_precision), t); !r)
      co_return r;
  }
  if (prism_constant_) {
    if (auto r = co_await simple(tmc_set_prism_corr_request(*prism_constant_), t); !r) co_return r;
  }
  if (edm_mode_) {
    if (auto r = co_await simple(tmc_set_edm_mode_request(edm_code(*edm_mode_)), t); !r)
      co_return r;
  }
  settings_sent_for_ = {client_.links_opened(), times_.restarts()};
  co_return result<void>{};
}

void geocom_instrument::close() {
  client_.close();
  tracking_ = false;
  sighting_ = false;
}

bool geocom_instrument::is_connected() const {
  return client_.is_open();
}

namespace {
// An answer the instrument may not have: nullopt for "not available", the error for any other.
template <class T>
result<std::optional<T>> optional_answer(result<T> answer) {
  if (answer) return std::optional<T>(std::move(*answer));
  if (answer.error() == drivers::instrument_condition::not_available)
    return std::optional<T>(std::nullopt);
  return result<std::optional<T>>(boost::system::in_place_error, answer.error());
}

std::string dotted(std::int64_t release, std::int64_t version, std::int64_t subversion) {
  return std::to_string(release) + "." + std::to_string(version) + "." + std::to_string(subversion);
}
}  // namespace

asio::awaitable<result<drivers::identity>> geocom_instrument::identify() {
  const auto t = client_.settings().timeout.normal;
  auto name = co_await typed(csv_get_instrument_name_request(), t, parse_csv_get_instrument_name);
  if (!name) co_return name.error();
  auto serial = co_await typed(csv_get_instrument_no_request(), t, parse_csv_get_instrument_no);
  if (!serial) co_return serial.error();
  auto sw = co_await typed(com_get_sw_version_request(), t, parse_com_get_sw_version);
  if (!sw) co_return sw.error();
  drivers::identity id;
  id.name = name->name;
  id.serial = std::to_string(serial->serial);
  id.sw_version = dotted(sw->release, sw->version, sw->subversion);
  // The firmware and the fitted options: every family since the TPS1100 answers them, but an
  // instrument that does not is still an instrument.
  auto firmware =
      optional_answer(co_await typed(csv_get_sw_version_request(), t, parse_csv_get_sw_version));
  if (!firmware) co_return firmware.error();
  if (*firmware)
    id.firmware = dotted((*firmware)->release, (*firmware)->version, (*firmware)->subversion);
  auto device = optional_answer(
      co_await typed(csv_get_device_config_request(), t, parse_csv_get_device_config));
  if (!device) co_return device.error();
  if (*device) {
    id.device_class = (*device)->device_class;
    id.device_options = static_cast<std::uint32_t>((*device)->device_type);
  }
  co_return id;
}

namespace {
drivers::level_status to_level_status(const lev_get_status_reply& s) {
  return {s.state == levelling_state::level, s.cross_incline, s.length_incline, s.compensator_range,
          std::nullopt};
}
}  // namespace

asio::awaitable<result<drivers::level_status>> geocom_instrument::read_level() {
  auto s = co_await typed(lev_get_status_request(), client_.settings().timeout.normal,
                          parse_lev_get_status);
  if (!s) co_return s.error();
  co_return to_level_status(*s);
}

asio::awaitable<result<drivers::level_status>> geocom_instrument::level() {
  const auto& t = client_.settings().timeout;
  if (auto started = co_await simple(lev_start_levelling_request(), t.normal); !started) {
    co_return started.error();
  }
  const auto deadline = steady_clock::now() + t.levelling;
  while (true) {
    auto s = co_await typed(lev_get_status_request(), t.normal, parse_lev_get_status);
    if (!s) co_return s.error();
    if (s->state == levelling_state::level) co_return to_level_status(*s);
    if (s->state == levelling_state::failed) co_return make_error_code(client_errc::vendor_failed);
    if (steady_clock::now() + t.poll_interval > deadline) {
      co_return make_error_code(client_errc::timeout);
    }
    co_await pause(t.poll_interval);
  }
}

asio::awaitable<result<drivers::north_seek_result>> geocom_instrument::north_seek() {
  const auto& t = client_.settings().timeout;
  if (auto started = co_await simple(gyr_start_north_seek_request(), t.normal); !started) {
    co_return started.error();
  }
  const auto deadline = steady_clock::now() + t.north_seek;
  while (true) {
    auto s = co_await typed(gyr_get_north_seek_result_request(), t.normal,
                            parse_gyr_get_north_seek_result);
    if (!s) co_return s.error();
    if (s->state == north_seek_state::done) {
      co_return drivers::north_seek_result{s->hz, s->gyro_azimuth, s->sigma, s->elapsed};
    }
    if (s->state == north_seek_state::failed) {
      co_return make_error_code(client_errc::vendor_failed);
    }
    if (steady_clock::now() + t.poll_interval > deadline) {
      co_return make_error_code(client_errc::timeout);
    }
    co_await pause(t.poll_interval);
  }
}

namespace {
// A reply that says the RPC is absent (GRC_COM_PROC_UNAVAIL, GRC_NOT_IMPL, ...) means false; any
// other error is the probe's failure.
template <class T>
result<bool> present(const result<T>& answer) {
  if (answer) return true;
  if (answer.error() == drivers::instrument_condition::not_available) return false;
  return result<bool>(boost::system::in_place_error, answer.error());
}
}  // namespace

asio::awaitable<result<drivers::capabilities>> geocom_instrument::probe() {
  const auto t = client_.settings().timeout.normal;
  drivers::capabilities c;
  // Queries and a harmless setting only: nothing starts, nothing moves.
  auto gyro = present(
      co_await typed(gyr_get_north_seek_result_request(), t, parse_gyr_get_north_seek_result));
  if (!gyro) co_return gyro.error();
  c.gyro = *gyro;
  auto lev = present(co_await typed(lev_get_status_request(), t, parse_lev_get_status));
  if (!lev) co_return lev.error();
  c.levelling_device = *lev;
  auto ps = present(co_await simple(aut_ps_enable_range_request(false), t));
  if (!ps) co_return ps.error();
  c.power_search = *ps;
  auto lock =
      present(co_await typed(aus_get_user_lock_state_request(), t, parse_aus_get_user_lock_state));
  if (!lock) co_return lock.error();
  c.lock = *lock;
  lock_ = *lock;
  co_return c;
}

asio::awaitable<result<drivers::level_status>> geocom_instrument::read_compensator() {
  auto a = co_await typed(tmc_get_angle1_request(incline_prg::measure),
                          client_.settings().timeout.measure, parse_tmc_get_angle1);
  if (!a) co_return a.error();
  drivers::level_status s;
  s.level = a->rc == 0;
  s.cross_tilt_rad = a->cross_incline;
  s.length_tilt_rad = a->length_incline;
  s.hz = a->hz;
  co_return s;
}

asio::awaitable<result<void>> geocom_instrument::point_at(double hz, double v) {
  co_return co_await simple(
      aut_make_positioning_request(hz, v, pos_mode::precise, atr_mode::position),
      client_.settings().timeout.positioning);
}

asio::awaitable<result<void>> geocom_instrument::fine_adjust(drivers::search_window window) {
  co_return co_await simple(
      aut_fine_adjust_request(2.0 * window.hz_half_width, 2.0 * window.v_half_width),
      client_.settings().timeout.fine_adjust);
}

asio::awaitable<result<void>> geocom_instrument::search(drivers::search_window window) {
  co_return co_await simple(
      aut_search_request(2.0 * window.hz_half_width, 2.0 * window.v_half_width),
      client_.settings().timeout.search);
}

asio::awaitable<result<void>> geocom_instrument::power_search(drivers::search_window window,
                                                              double min_range_m,
                                                              double max_range_m) {
  const auto& t = client_.settings().timeout;
  auto here = co_await typed(tmc_get_angle5_request(incline_prg::automatic), t.normal,
                             parse_tmc_get_angle5);
  if (!here) co_return here.error();
  if (auto r =
          co_await simple(aut_set_search_area_request(here->hz, here->v, 2.0 * window.hz_half_width,
                                                      2.0 * window.v_half_width, true),
                          t.normal);
      !r) {
    co_return r;
  }
  if (auto r = co_await simple(aut_ps_enable_range_request(true), t.normal); !r) co_return r;
  // Whole metres, the band at least 10 m wide and at most 400 m far, as AUT_PS_SetRange takes it.
  auto min_m = static_cast<std::int64_t>(std::floor(std::max(min_range_m, 0.0)));
  auto max_m = static_cast<std::int64_t>(std::ceil(std::max(max_range_m, min_range_m)));
  if (max_m - min_m < ps_min_band_m) {
    const std::int64_t grow = ps_min_band_m - (max_m - min_m);
    min_m = std::max<std::int64_t>(0, min_m - (grow + 1) / 2);
    max_m = min_m + std::max(max_m - min_m, ps_min_band_m);
  }
  max_m = std::min<std::int64_t>(max_m, ps_max_range_m);
  min_m = std::min<std::int64_t>(min_m, max_m - ps_min_band_m);
  if (auto r = co_await simple(aut_ps_set_range_request(min_m, max_m), t.normal); !r) co_return r;
  co_return co_await simple(aut_ps_search_window_request(), t.power_search);
}

asio::awaitable<result<void>> geocom_instrument::lock_in() {
  const auto& t = client_.settings().timeout;
  if (lock_) {
    auto r = co_await simple(aus_set_user_lock_state_request(true), t.normal);
    if (r) co_return co_await simple(aut_lock_in_request(), t.lock_in);
    if (r.error() != drivers::instrument_condition::not_available) co_return r;
    lock_ = false;  // no lock on this instrument: sight the prism instead, from now on
  }
  co_return co_await sight();
}

asio::awaitable<result<void>> geocom_instrument::sight() {
  co_return co_await simple(aut_fine_adjust_request(2.0 * sight_half_width, 2.0 * sight_half_width),
                            client_.settings().timeout.fine_adjust);
}

asio::awaitable<result<bool>> geocom_instrument::lock_status() {
  auto s = co_await typed(mot_read_lock_status_request(), client_.settings().timeout.normal,
                          parse_mot_read_lock_status);
  if (!s) co_return result<bool>(boost::system::in_place_error, s.error());
  co_return s->status == lock_status::locked_in;
}

asio::awaitable<result<drivers::measurement>> geocom_instrument::measure() {
  const auto& cfg = client_.settings();
  if (sighting_) {
    // Tracking without a lock: the ATR finds the prism again, near where it was, every time.
    if (auto r = co_await sight(); !r) co_return r.error();
  }
  if (!tracking_) {
    auto started = co_await simple(
        tmc_do_measure_request(measure_prg::def_dist, incline_prg::automatic), cfg.timeout.normal);
    if (!started) co_return started.error();
  }
  if (!settled()) {
    if (auto r = co_await settle(); !r) co_return r.error();
  }
  if (!full_meas_) co_return co_await measure_simple();
  auto answered =
      co_await client_.call(tmc_get_full_meas_request(cfg.meas_wait, incline_prg::automatic),
                            cfg.timeout.measure + cfg.meas_wait);
  if (!answered) co_return answered.error();
  auto full = parse_tmc_get_full_meas(answered->message);
  if (!full && full.error() == drivers::instrument_condition::not_available) {
    // An instrument without TMC_GetFullMeas (an older family): the older RPCs from now on.
    full_meas_ = false;
    co_return co_await measure_simple();
  }
  if (!full) co_return full.error();

  drivers::measurement m;
  m.hz = full->hz;
  m.v = full->v;
  m.cross_incline = full->cross_incline;
  m.length_incline = full->length_incline;
  m.received_at = answered->received_at;
  m.warning = rc_severity(full->rc) == drivers::severity::warning;
  if (rc_angles_only(full->rc)) {
    // Angles only: no distance, and its time stamp means nothing.
    m.measured_at = times_.without_instrument_time(m.received_at);
  } else {
    m.slope = full->slope_distance;
    m.measured_at =
        times_.map(full->dist_time, m.received_at,
                   tracking_ ? cfg.tracking_latency.value_or(cfg.latency) : cfg.latency);
  }
  co_return m;
}

asio::awaitable<result<drivers::measurement>> geocom_instrument::measure_simple() {
  const auto& cfg = client_.settings();
  // The tilt comes from TMC_GetAngle1: with every measurement outside tracking, and with every
  // tenth while tracking (a second at 10 Hz: enough to see a support move). Counted, not timed,
  // so the same replies always lead to the same requests (a trace replays).
  if (!tracking_ || simple_measurements_ % incline_every == 0) {
    auto a = co_await typed(tmc_get_angle1_request(incline_prg::measure), cfg.timeout.measure,
                            parse_tmc_get_angle1);
    if (!a) co_return a.error();
    incline_ = {a->cross_incline, a->length_incline};
  }
  ++simple_measurements_;
  auto answered =
      co_await client_.call(tmc_get_simple_mea_request(cfg.meas_wait, incline_prg::automatic),
                            cfg.timeout.measure + cfg.meas_wait);
  if (!answered) co_return answered.error();
  auto simple = parse_tmc_get_simple_mea(answered->message);
  if (!simple) co_return simple.error();
  drivers::measurement m;
  m.hz = simple->hz;
  m.v = simple->v;
  m.cross_incline = incline_.first;
  m.length_incline = incline_.second;
  m.received_at = answered->received_at;
  m.warning = rc_severity(simple->rc) == drivers::severity::warning;
  // No instrument time in these replies: the receipt time minus the configured latency.
  m.measured_at = times_.without_instrument_time(m.received_at);
  if (!rc_angles_only(simple->rc)) m.slope = simple->slope_distance;
  co_return m;
}

asio::awaitable<result<void>> geocom_instrument::start_tracking() {
  if (!lock_) {
    // No lock to follow the prism: a sight and a single distance per measurement (measure()), so
    // the EDM's continuous mode, set for tracking, goes back to single distances.
    if (edm_mode_ == drivers::edm_mode::tracking_continuous) {
      if (auto r = co_await set_edm_mode(drivers::edm_mode::single_standard); !r) co_return r;
    }
    // The ATR mode on: the angles are measured to the prism's centre, where it is at the
    // measurement, not where the telescope was left by the sight.
    if (auto r = co_await simple(aus_set_user_atr_state_request(true),
                                 client_.settings().timeout.normal);
        !r)
      co_return r;
    sighting_ = true;
    co_return result<void>{};
  }
  // From the TPS1200 on there is no tracking program (2): continuous distances are the EDM's
  // continuous mode, started by the default-distance program. The older program only without it.
  const auto program = edm_mode_ == drivers::edm_mode::tracking_continuous ? measure_prg::def_dist
                                                                           : measure_prg::trk_dist;
  auto r = co_await simple(tmc_do_measure_request(program, incline_prg::automatic),
                           client_.settings().timeout.normal);
  if (r) tracking_ = true;
  co_return r;
}

asio::awaitable<result<void>> geocom_instrument::stop_tracking() {
  const auto t = client_.settings().timeout.normal;
  // Whatever the answer, measurements from now on start their own distance (TMC_DoMeasure): after
  // a failed stop, or a reboot that ended tracking unseen, a stale flag would give angles only.
  tracking_ = false;
  if (std::exchange(sighting_, false))  // nothing was started but the ATR mode
    co_return co_await simple(aus_set_user_atr_state_request(false), t);
  auto stopped =
      co_await simple(tmc_do_measure_request(measure_prg::stop, incline_prg::automatic), t);
  if (!stopped) co_return stopped;
  if (auto r = co_await simple(aus_set_user_lock_state_request(false), t); !r) co_return r;
  // Back to single distances, so that a measurement outside tracking is one distance again.
  if (edm_mode_ == drivers::edm_mode::tracking_continuous)
    co_return co_await set_edm_mode(drivers::edm_mode::single_standard);
  co_return result<void>{};
}

asio::awaitable<result<void>> geocom_instrument::set_prism_constant(double metres) {
  auto r = co_await simple(tmc_set_prism_corr_request(metres), client_.settings().timeout.normal);
  if (r) prism_constant_ = metres;
  co_return r;
}

asio::awaitable<result<void>> geocom_instrument::set_edm_mode(drivers::edm_mode mode) {
  auto r =
      co_await simple(tmc_set_edm_mode_request(edm_code(mode)), client_.settings().timeout.normal);
  if (r) edm_mode_ = mode;
  co_return r;
}

}  // namespace gyrorts::geocom

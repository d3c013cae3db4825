// scripted_instrument.cpp: the scripted instrument's answers: plain geometry and scripted faults.
#include "tests/service/scripted_instrument.hpp"

#include "drivers/instrument_error.hpp"
#include "drivers/use_tuple.hpp"
#include "geo/angles.hpp"

#include <boost/asio/steady_timer.hpp>
#include <boost/asio/this_coro.hpp>

#include <cmath>
#include <string>

namespace gyrorts::test {
namespace {

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class fake_category_impl final : public boost::system::error_category {
 public:
  const char* name() const noexcept override { return "scripted-instrument"; }
  std::string message(int value) const override {
    switch (static_cast<fake_errc>(value)) {
      case fake_errc::link_down:
        return "scripted: link down";
      case fake_errc::no_answer:
        return "scripted: no answer";
      case fake_errc::busy:
        return "scripted: busy";
      case fake_errc::no_prism:
        return "scripted: no prism in the window";
      case fake_errc::two_prisms:
        return "scripted: two prisms in the window";
      case fake_errc::failed:
        return "scripted: failed";
      case fake_errc::unavailable:
        return "scripted: not available on this instrument";
    }
    return "scripted: " + std::to_string(value);
  }
  boost::system::error_condition default_error_condition(int value) const noexcept override {
    using c = drivers::instrument_condition;
    switch (static_cast<fake_errc>(value)) {
      case fake_errc::link_down:
        return drivers::make_error_condition(c::link_lost);
      case fake_errc::no_answer:
        return drivers::make_error_condition(c::timeout);
      case fake_errc::busy:
        return drivers::make_error_condition(c::busy);
      case fake_errc::no_prism:
        return drivers::make_error_condition(c::no_target);
      case fake_errc::two_prisms:
        return drivers::make_error_condition(c::several_targets);
      case fake_errc::unavailable:
        return drivers::make_error_condition(c::not_available);
      case fake_errc::failed:
        break;
    }
    return drivers::make_error_condition(c::instrument_fault);
  }
};
#pragma GCC diagnostic pop

}  // namespace

const boost::system::error_category& fake_category() noexcept {
  static const fake_category_impl instance;
  return instance;
}

boost::system::error_code make_error_code(fake_errc code) noexcept {
  return {static_cast<int>(code), fake_category()};
}

fake_prism* instrument_script::prism(const std::string& id) {
  for (auto& p : prisms)
    if (p.id == id) return &p;
  return nullptr;
}

instrument_script::sight instrument_script::sight_of(const fake_prism& p) const {
  const double dn = p.mark.northing - station.northing;
  const double de = p.mark.easting - station.easting;
  const double dh = (p.mark.height + p.reflector_height) - (station.height + instrument_height);
  const double horizontal = std::hypot(dn, de);
  return {geo::normalize_2pi(std::atan2(de, dn) - omega), std::atan2(horizontal, dh),
          std::hypot(horizontal, dh)};
}

scripted_instrument::scripted_instrument(std::shared_ptr<instrument_script> script)
    : script_(std::move(script)) {}

boost::system::error_code scripted_instrument::begin(const char* operation) {
  auto& s = *script_;
  s.calls.emplace_back(operation);
  if (!s.connected) return make_error_code(fake_errc::link_down);
  auto& queue = s.fail_next[operation];
  if (queue.empty()) return {};
  const auto code = queue.front();
  queue.pop_front();
  if (code == fake_errc::link_down || code == fake_errc::no_answer) s.connected = false;
  return make_error_code(code);
}

boost::asio::awaitable<boost::system::error_code> scripted_instrument::hold(const char* operation) {
  const auto it = script_->takes.find(operation);
  if (it == script_->takes.end() || it->second.count() <= 0) co_return boost::system::error_code{};
  boost::asio::steady_timer busy(co_await boost::asio::this_coro::executor, it->second);
  const auto [ec] = co_await busy.async_wait(drivers::use_tuple);
  if (!ec) co_return boost::system::error_code{};
  script_->calls.push_back(std::string(operation) + " cancelled");
  co_return make_error_code(fake_errc::failed);
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::connect() {
  auto& s = *script_;
  s.calls.emplace_back("connect");
  if (s.refuse_connect) co_return make_error_code(fake_errc::link_down);
  s.connected = true;
  s.tracking = false;
  co_return drivers::result<void>{};
}

void scripted_instrument::close() {
  script_->connected = false;
  script_->tracking = false;
}

bool scripted_instrument::is_connected() const {
  return script_->connected;
}

boost::asio::awaitable<drivers::result<drivers::identity>> scripted_instrument::identify() {
  if (auto ec = begin("identify")) co_return ec;
  drivers::identity who;
  who.name = "Scripted RTS";
  who.serial = "1";
  who.sw_version = "1.0.0";
  who.device_options = script_->device_options;
  co_return who;
}

boost::asio::awaitable<drivers::result<drivers::capabilities>> scripted_instrument::probe() {
  if (auto ec = begin("probe")) co_return ec;
  co_return script_->has;
}

boost::asio::awaitable<drivers::result<drivers::level_status>>
scripted_instrument::read_compensator() {
  if (auto ec = begin("read_compensator")) co_return ec;
  const auto& s = *script_;
  const bool within = std::hypot(s.cross_tilt, s.length_tilt) <= s.compensator_range;
  co_return drivers::level_status{within, s.cross_tilt, s.length_tilt, 0.0, s.hz};
}

boost::asio::awaitable<drivers::result<drivers::level_status>> scripted_instrument::level() {
  if (auto ec = begin("level")) co_return ec;
  if (!script_->has.levelling_device) co_return make_error_code(fake_errc::unavailable);
  if (auto ec = co_await hold("level")) co_return ec;
  co_return drivers::level_status{script_->level_ok, script_->cross_tilt, script_->length_tilt,
                                  geo::arcsec_to_rad(240.0), std::nullopt};
}

boost::asio::awaitable<drivers::result<drivers::level_status>> scripted_instrument::read_level() {
  if (auto ec = begin("read_level")) co_return ec;
  co_return drivers::level_status{script_->level_ok, script_->cross_tilt, script_->length_tilt,
                                  geo::arcsec_to_rad(240.0), std::nullopt};
}

boost::asio::awaitable<drivers::result<drivers::north_seek_result>>
scripted_instrument::north_seek() {
  if (auto ec = begin("north_seek")) co_return ec;
  if (!script_->has.gyro) co_return make_error_code(fake_errc::unavailable);
  if (auto ec = co_await hold("north_seek")) co_return ec;
  // With the gyro constant and the convergence both zero, the gyro azimuth of the pointing is its
  // grid azimuth: omega + hz.
  const auto& s = *script_;
  co_return drivers::north_seek_result{s.hz, geo::normalize_2pi(s.omega + s.hz + s.gyro_error),
                                       geo::arcsec_to_rad(20.0), std::chrono::milliseconds(1)};
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::point_at(double hz, double v) {
  if (auto ec = begin("point_at")) co_return ec;
  script_->hz = geo::normalize_2pi(hz);
  script_->v = v;
  script_->locked.clear();
  co_return drivers::result<void>{};
}

boost::system::error_code scripted_instrument::find(drivers::search_window window, double min_range,
                                                    double max_range) {
  auto& s = *script_;
  const fake_prism* seen = nullptr;
  int count = 0;
  for (const auto& p : s.prisms) {
    if (p.hidden) continue;
    const auto at = s.sight_of(p);
    if (std::abs(geo::angle_difference(at.hz, s.hz)) > window.hz_half_width + 1e-12) continue;
    if (std::abs(at.v - s.v) > window.v_half_width + 1e-12) continue;
    const double horizontal = at.slope * std::sin(at.v);
    if (horizontal < min_range || horizontal > max_range) continue;
    seen = &p;
    ++count;
  }
  if (count == 0) return make_error_code(fake_errc::no_prism);
  if (count > 1) return make_error_code(fake_errc::two_prisms);
  const auto at = s.sight_of(*seen);
  s.hz = at.hz;
  s.v = at.v;
  s.locked = seen->id;
  return {};
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::fine_adjust(
    drivers::search_window window) {
  if (auto ec = begin("fine_adjust")) co_return ec;
  if (auto missed = find(window, 0.0, 1e9)) co_return missed;
  co_return drivers::result<void>{};
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::search(
    drivers::search_window window) {
  if (auto ec = begin("search")) co_return ec;
  if (auto ec = co_await hold("search")) co_return ec;
  if (auto missed = find(window, 0.0, 1e9)) co_return missed;
  co_return drivers::result<void>{};
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::power_search(
    drivers::search_window window, double min_range_m, double max_range_m) {
  if (auto ec = begin("power_search")) co_return ec;
  if (!script_->has.power_search) co_return make_error_code(fake_errc::unavailable);
  if (auto missed = find(window, min_range_m, max_range_m)) co_return missed;
  co_return drivers::result<void>{};
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::lock_in() {
  if (auto ec = begin("lock_in")) co_return ec;
  if (script_->locked.empty()) co_return make_error_code(fake_errc::no_prism);
  co_return drivers::result<void>{};
}

boost::asio::awaitable<drivers::result<bool>> scripted_instrument::lock_status() {
  if (auto ec = begin("lock_status"))
    co_return drivers::result<bool>(boost::system::in_place_error, ec);
  co_return drivers::result<bool>(boost::system::in_place_value, !script_->locked.empty());
}

boost::asio::awaitable<drivers::result<drivers::measurement>> scripted_instrument::measure() {
  if (auto ec = begin("measure")) co_return ec;
  if (auto ec = co_await hold("measure")) co_return ec;
  auto& s = *script_;
  drivers::measurement m;
  m.cross_incline = s.cross_tilt;
  m.length_incline = s.length_tilt;
  m.received_at = drivers::clock::now();
  m.measured_at = m.received_at;
  const fake_prism* p = s.locked.empty() ? nullptr : s.prism(s.locked);
  if (p && !p->hidden) {
    // Locked (or pointed exactly at it): the telescope follows the prism.
    const auto at = s.sight_of(*p);
    s.hz = at.hz;
    s.v = at.v;
    m.slope = at.slope;
  }
  // Hidden or nowhere: the angles of the pointing and no distance.
  m.hz = s.hz;
  m.v = s.v;
  co_return m;
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::start_tracking() {
  if (auto ec = begin("start_tracking")) co_return ec;
  script_->tracking = true;
  co_return drivers::result<void>{};
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::stop_tracking() {
  if (auto ec = begin("stop_tracking")) co_return ec;
  script_->tracking = false;
  co_return drivers::result<void>{};
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::set_prism_constant(double) {
  if (auto ec = begin("set_prism_constant")) co_return ec;
  co_return drivers::result<void>{};
}

boost::asio::awaitable<drivers::result<void>> scripted_instrument::set_edm_mode(drivers::edm_mode) {
  if (auto ec = begin("set_edm_mode")) co_return ec;
  co_return drivers::result<void>{};
}

}  // namespace gyrorts::test

// scripted_instrument.hpp: a drivers::instrument without I/O for station tests: a small world
// (the true station, its orientation, prisms) that answers like an instrument, and scripted faults.
#pragma once

#include "drivers/instrument.hpp"
#include "geo/types.hpp"

#include <boost/asio/awaitable.hpp>
#include <boost/system/error_category.hpp>

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::test {

// The fake's own error codes: it is an instrument of another make, whose codes reach the station
// only through drivers::instrument_condition (its category maps them).
enum class fake_errc : int {
  link_down = 1,
  no_answer,
  busy,
  no_prism,
  two_prisms,
  failed,
  unavailable
};
const boost::system::error_category& fake_category() noexcept;
boost::system::error_code make_error_code(fake_errc code) noexcept;

struct fake_prism {
  std::string id;
  geo::grid_point mark;
  double reflector_height = 0.0;
  bool hidden = false;  // behind a support leg: no lock, no distance
};

// Everything the test sees and changes; the instrument holds it shared, so the test can move a
// prism, tilt the support or cut the link while the station owns the instrument.
struct instrument_script {
  // The world.
  geo::grid_point station;
  double instrument_height = 0.0;
  double omega = 0.0;       // grid azimuth of the circle's zero, rad
  double gyro_error = 0.0;  // rad, added to every north seek
  bool level_ok = true;
  double cross_tilt = 0.0, length_tilt = 0.0;  // rad
  std::vector<fake_prism> prisms;
  std::uint64_t restarts = 0;  // raise it to simulate a reboot (the clock went back)
  // What it has (probe); level and north_seek of an absent function fail as "not available".
  drivers::capabilities has{true, true, true, true};
  // CSV_GetDeviceConfig's option bits the instrument reports (motorised 0x4, ATR 0x8), if any.
  std::optional<std::uint32_t> device_options;
  double compensator_range = 240.0 * 3.14159265358979323846 / 648000.0;  // rad

  // The state of the instrument.
  bool connected = false;
  bool tracking = false;
  double hz = 0.4, v = 1.5;  // where the telescope points
  std::string locked;        // id of the prism the ATR is on, empty when none
  std::map<std::string, std::deque<fake_errc>> fail_next;  // per operation, taken in turn
  bool refuse_connect = false;  // every connect fails (the instrument is away)
  // How long an operation takes ("level", "north_seek", "search", "measure"; steady time); one
  // cancelled meanwhile is logged as "<operation> cancelled" and fails.
  std::map<std::string, std::chrono::milliseconds> takes;
  std::vector<std::string> calls;  // every operation, in order

  fake_prism* prism(const std::string& id);
  // Where the telescope must point to see a prism, and the distance to it (plain geometry).
  struct sight {
    double hz, v, slope;
  };
  sight sight_of(const fake_prism& p) const;
};

class scripted_instrument final : public drivers::instrument {
 public:
  explicit scripted_instrument(std::shared_ptr<instrument_script> script);

  boost::asio::awaitable<drivers::result<void>> connect() override;
  void close() override;
  bool is_connected() const override;
  boost::asio::awaitable<drivers::result<drivers::identity>> identify() override;
  boost::asio::awaitable<drivers::result<drivers::level_status>> level() override;
  boost::asio::awaitable<drivers::result<drivers::level_status>> read_level() override;
  boost::asio::awaitable<drivers::result<drivers::north_seek_result>> north_seek() override;
  boost::asio::awaitable<drivers::result<drivers::capabilities>> probe() override;
  boost::asio::awaitable<drivers::result<drivers::level_status>> read_compensator() override;
  boost::asio::awaitable<drivers::result<void>> point_at(double hz, double v) override;
  boost::asio::awaitable<drivers::result<void>> fine_adjust(drivers::search_window window) override;
  boost::asio::awaitable<drivers::result<void>> search(drivers::search_window window) override;
  boost::asio::awaitable<drivers::result<void>> power_search(drivers::search_window window,
                                                             double min_range_m,
                                                             double max_range_m) override;
  boost::asio::awaitable<drivers::result<void>> lock_in() override;
  boost::asio::awaitable<drivers::result<bool>> lock_status() override;
  boost::asio::awaitable<drivers::result<drivers::measurement>> measure() override;
  boost::asio::awaitable<drivers::result<void>> start_tracking() override;
  boost::asio::awaitable<drivers::result<void>> stop_tracking() override;
  boost::asio::awaitable<drivers::result<void>> set_prism_constant(double metres) override;
  boost::asio::awaitable<drivers::result<void>> set_edm_mode(drivers::edm_mode mode) override;
  std::uint64_t restarts() const override { return script_->restarts; }

 private:
  // Logs the call; the link's state or a scripted fault, if either stops it.
  boost::system::error_code begin(const char* operation);
  // Waits as long as script.takes says the operation takes; an error when cancelled meanwhile.
  boost::asio::awaitable<boost::system::error_code> hold(const char* operation);
  // The one visible prism within the window around the pointing, or why there is none.
  boost::system::error_code find(drivers::search_window window, double min_range, double max_range);

  std::shared_ptr<instrument_script> script_;
};

}  // namespace gyrorts::test

namespace boost::system {
template <>
struct is_error_code_enum<gyrorts::test::fake_errc> : std::true_type {};
}  // namespace boost::system

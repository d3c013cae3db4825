// station_rig.hpp: a real service::station on an io_context, driven over a scripted instrument.
#pragma once

#include "service/station/station.hpp"
#include "tests/service/scripted_instrument.hpp"

#include <boost/asio/io_context.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gyrorts::test {

// A face 40..100 m north of a station hung at (5000, 3000, -300); the circle's zero points 30 deg
// east of grid north. Control points CP1 (south-west) and CP2 (south-east); the shearer's prism
// "face-1" runs along a corridor 40 m north.
struct station_rig {
  boost::asio::io_context io;
  std::shared_ptr<instrument_script> script = std::make_shared<instrument_script>();
  service::station_config config;
  std::shared_ptr<service::catalogue> items = std::make_shared<service::catalogue>();
  std::shared_ptr<service::station> station;
  std::vector<service::station_event> events;
  std::vector<service::fix> fixes;
  std::vector<service::setup_record> setups;
  // Gyro calibrations: what the station stored (ids 1, 2, ...), a store that fails when
  // `store_fails`, and the accepted constant the station is given (none: the configured one).
  std::vector<service::records::gyro_calibration_record> calibrations;
  bool store_fails = false;
  std::optional<service::records::accepted_gyro_constant> accepted;

  station_rig();
  // Makes the station from `config`, `items` and `script` (change them first) and starts it.
  void start();
  ~station_rig();

  service::station_state state() const;
  // Runs the io_context until `done` holds or `limit` of wall time passed; returns `done()`.
  bool run_until(const std::function<bool()>& done,
                 std::chrono::milliseconds limit = std::chrono::milliseconds(5000));
  bool reach(service::station_state s,
             std::chrono::milliseconds limit = std::chrono::milliseconds(5000));
  // An instruction as the API gives it (role operator); the station's answer.
  service::result<std::string> command(const std::string& name,
                                       std::optional<std::string> target = std::nullopt);
  // POST /stations/{id}/gyro_calibrations as the API gives it (role operator).
  service::result<std::string> calibrate(int runs);
  // The state changes so far as "from -event-> to" lines ("event" is the reason's first word).
  std::vector<std::string> transitions() const;
  bool saw_transition(const std::string& from, const std::string& to) const;
  // A state change from -> to caused by `event` (its reason starts with the event's name).
  bool saw_transition(const std::string& from, const std::string& event,
                      const std::string& to) const;
  // How often the station has entered `state` so far.
  std::size_t entries(const std::string& state) const;
  const service::station_event* last_change_to(const std::string& state) const;
  // Awaits station::shutdown(); true when it returned (within 5 s of wall time).
  bool shutdown();

 private:
  bool stopped_ = false;
};

}  // namespace gyrorts::test

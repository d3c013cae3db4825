// node_manager.hpp: the stations of one service, their shared catalogue, and where their results
// go.
#pragma once

#include "service/config/config.hpp"
#include "service/errors.hpp"
#include "service/station/station.hpp"

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/awaitable.hpp>

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>
#include <vector>

namespace gyrorts::service {

// Makes a station's instrument; its I/O runs on the given executor (the station's strand).
using instrument_factory = std::function<std::unique_ptr<drivers::instrument>(
    boost::asio::any_io_executor, const station_config&)>;

// Where the stations' results go besides the hub (the store); every call must not block.
struct result_sinks {
  std::function<void(const fix&)> on_fix;
  std::function<void(const station_event&)> on_event;
  std::function<void(const setup_record&)> on_setup;
  // The last seq and set-up id used by a station (from the store and journal), so that numbers
  // never repeat across restarts.
  std::function<std::int64_t(std::string_view station)> last_seq;
  std::function<std::int64_t(std::string_view station)> last_setup_id;
  // The station's last set-up (from the store and journal): where the next set-up starts and the
  // corridors' anchors, taken back at start (empty: none).
  std::function<std::optional<setup_record>(std::string_view station)> last_setup;
  // Gyro calibrations: stored before they are done, and the accepted constants (see
  // station_sinks); empty: no calibrations.
  decltype(station_sinks::store_calibration) store_calibration;
  decltype(station_sinks::accepted_constant) accepted_constant;
};

class node_manager {
 public:
  node_manager(boost::asio::any_io_executor executor, service_config config,
               instrument_factory make_instrument, result_sinks sinks);

  // Starts every station: each on its own strand with its own instrument connection; a station's
  // failure never stops another.
  void start();
  boost::asio::awaitable<void> shutdown();

  const service_config& config() const { return config_; }
  std::vector<std::shared_ptr<station>> stations() const { return stations_; }
  std::shared_ptr<station> find(std::string_view id) const;

  std::shared_ptr<const catalogue> items() const;
  // Replaces the catalogue's list for every station. Each entry is valid (the caller parsed it);
  // a list without an id that a station uses is refused (errc::invalid_value, naming the id and
  // the station) and changes nothing.
  result<void> replace_control_points(std::vector<control_point_config> list,
                                      std::int64_t version = 0);
  result<void> replace_targets(std::vector<target_config> list, std::int64_t version = 0);
  // The same refusal without replacing anything.
  result<void> check_control_points(const std::vector<control_point_config>& list) const;
  result<void> check_targets(const std::vector<target_config>& list) const;
  // The stored versions the configured lists are (at start, before the first set-up).
  void set_list_versions(std::int64_t control_points_version, std::int64_t targets_version);

 private:
  void replace(std::shared_ptr<const catalogue> next, bool reanchor = false);

  boost::asio::any_io_executor executor_;
  service_config config_;
  instrument_factory make_instrument_;
  result_sinks sinks_;
  std::vector<std::shared_ptr<station>> stations_;
  mutable std::mutex mutex_;
  std::shared_ptr<const catalogue> items_;
};

}  // namespace gyrorts::service

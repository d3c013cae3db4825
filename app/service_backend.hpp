// service_backend.hpp: api::backend implemented over the node manager, the hub and the store.
#pragma once

#include "api/backend.hpp"
#include "service/hub/fix_hub.hpp"
#include "service/mqtt/mqtt_stats.hpp"
#include "service/records/gyro_calibration.hpp"
#include "service/station/node_manager.hpp"
#include "service/store/site_versions.hpp"

#include <functional>
#include <mutex>

namespace gyrorts::app {

// What the backend asks of the store. Each function may block (it runs on a worker thread, never
// on an I/O thread) and throws on database failure; empty functions mean "no database".
struct store_queries {
  std::function<bool()> database_up;
  std::function<std::size_t()> queue_depth;
  std::function<std::vector<service::fix>(const api::track_query&)> tracks;
  std::function<std::vector<service::target_fix>(const api::track_query&)> target_track;
  std::function<service::availability_inputs(const api::availability_query&)> availability_inputs;
  std::function<std::vector<service::fix>(std::string_view station, std::int64_t since,
                                          std::size_t limit)>
      fixes_since;
  std::function<std::vector<service::station_event>(std::string_view station, std::size_t limit)>
      events;
  std::function<std::vector<service::setup_record>(const std::optional<std::string>& station)>
      setups;
  std::function<std::string()> metrics;
  // The site's lists: a PUT's new version with the table's rows, in one transaction (returns the
  // stored version); every version of a kind, oldest first. Empty: no database, PUTs refused.
  std::function<service::store::list_version(const service::store::list_version&,
                                             const std::vector<service::store::control_point_row>&)>
      store_control_points;
  std::function<service::store::list_version(const service::store::list_version&,
                                             const std::vector<service::store::target_row>&)>
      store_targets;
  std::function<std::vector<service::store::list_version>(const std::string& kind)> list_versions;
  // Not the store's, but asked for beside it: the MQTT output's figures; empty: no MQTT.
  std::function<service::mqtt::mqtt_stats()> mqtt;
  // Gyro calibrations (empty: no database): a station's, oldest first; one by id; accepting one
  // (nothing when it is accepted already), which also makes it its instrument's constant.
  std::function<std::vector<service::records::gyro_calibration_record>(const std::string& station)>
      gyro_calibrations;
  std::function<std::optional<service::records::gyro_calibration_record>(std::int64_t id)>
      gyro_calibration;
  std::function<std::optional<service::records::gyro_calibration_record>(std::int64_t id,
                                                                         const std::string& by)>
      accept_gyro_calibration;
};

class service_backend final : public api::backend {
 public:
  service_backend(boost::asio::any_io_executor blocking_executor, service::node_manager& nodes,
                  service::fix_hub& hub, store_queries store);

  api::health_view health() override;
  std::vector<api::station_view> stations() override;
  service::result<api::station_view> station(std::string_view id) override;
  boost::asio::awaitable<service::result<std::vector<service::station_event>>> station_events(
      std::string_view id, std::size_t limit) override;
  boost::asio::awaitable<service::result<std::string>> command(
      const api::command_request& request) override;
  nlohmann::json control_points() override;
  nlohmann::json targets() override;
  boost::asio::awaitable<service::result<nlohmann::json>> put_control_points(
      const nlohmann::json& list, const std::string& actor) override;
  boost::asio::awaitable<service::result<nlohmann::json>> put_targets(
      const nlohmann::json& list, const std::string& actor) override;
  boost::asio::awaitable<service::result<nlohmann::json>> list_history(std::string kind) override;
  boost::asio::awaitable<service::result<std::vector<service::setup_record>>> setups(
      std::optional<std::string> station) override;
  boost::asio::awaitable<service::result<std::vector<service::fix>>> tracks(
      const api::track_query& query) override;
  boost::asio::awaitable<service::result<std::vector<service::target_fix>>> target_track(
      const api::track_query& query) override;
  boost::asio::awaitable<service::result<nlohmann::json>> analysis(
      const api::analysis_query& query) override;
  boost::asio::awaitable<service::result<service::availability_inputs>> availability_inputs(
      const api::availability_query& query) override;
  boost::asio::awaitable<service::result<std::vector<service::fix>>> fixes_since(
      std::string_view station, std::int64_t since_seq, std::size_t limit) override;
  service::fix_hub& hub() override { return hub_; }
  std::string crs() override;
  std::string extra_metrics() override;
  std::optional<service::mqtt::mqtt_stats> mqtt_stats() override;
  boost::asio::awaitable<service::result<std::string>> start_gyro_calibration(
      const std::string& station, int runs, const std::string& role,
      const std::string& actor) override;
  boost::asio::awaitable<service::result<nlohmann::json>> gyro_calibrations(
      const std::string& station) override;
  boost::asio::awaitable<service::result<nlohmann::json>> accept_gyro_calibration(
      const std::string& station, std::int64_t id, const std::string& actor) override;

 private:
  api::station_view view_of(const service::station& s) const;
  // Runs a blocking store call on the worker executor and returns its value or db_unavailable.
  template <class T, class F>
  boost::asio::awaitable<service::result<T>> blocking(F&& call);

  boost::asio::any_io_executor blocking_;
  service::node_manager& nodes_;
  service::fix_hub& hub_;
  store_queries store_;
  std::string crs_;
  std::optional<service::site_model> site_;  // the grid and geoid separation (set in the ctor)
  // One PUT at a time stores and replaces, so the served list is always the newest stored one.
  std::mutex put_mutex_;
};

}  // namespace gyrorts::app

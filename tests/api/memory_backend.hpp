// memory_backend.hpp: an in-memory api::backend for the api tests: a tiny service of a few
// stations.
#pragma once

#include "api/backend.hpp"
#include "service/hub/fix_hub.hpp"

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace gyrorts::api::testing {

// Stations "s1" and "s2" start "idle"; targets "t1", "t2"; control point "cp1". Commands move the
// state along a small transition table; fixes go to a vector (the "database") and the hub.
class memory_backend : public backend {
 public:
  explicit memory_backend(service::hub_options options = {});

  // Test controls.
  void set_database_up(bool up);
  void set_state(const std::string& station, const std::string& state);
  std::string state_of(const std::string& station);
  // A fix with deterministic values derived from (station, target, seq).
  static service::fix make_fix(const std::string& station, const std::string& target,
                               std::int64_t seq);
  // Into the "database" and the hub / the database only (as if published before a restart).
  void record(const service::fix& value);
  void store_only(const service::fix& value);
  std::vector<service::fix> stored();
  std::size_t fixes_since_calls() const;
  // Into the "database" of fused tracks.
  void record_target_fix(const service::target_fix& value);

  // backend
  health_view health() override;
  std::vector<station_view> stations() override;
  result<station_view> station(std::string_view id) override;
  boost::asio::awaitable<result<std::vector<service::station_event>>> station_events(
      std::string_view id, std::size_t limit) override;
  boost::asio::awaitable<result<std::string>> command(const command_request& request) override;
  nlohmann::json control_points() override;
  nlohmann::json targets() override;
  boost::asio::awaitable<result<nlohmann::json>> put_control_points(
      const nlohmann::json& list, const std::string& actor) override;
  boost::asio::awaitable<result<nlohmann::json>> put_targets(const nlohmann::json& list,
                                                             const std::string& actor) override;
  // Each accepted PUT is a version {"version", "by", "<kind>"} (no times: a test double).
  boost::asio::awaitable<result<nlohmann::json>> list_history(std::string kind) override;
  boost::asio::awaitable<result<std::vector<service::setup_record>>> setups(
      std::optional<std::string> station) override;
  boost::asio::awaitable<result<std::vector<service::fix>>> tracks(
      const track_query& query) override;
  boost::asio::awaitable<result<std::vector<service::target_fix>>> target_track(
      const track_query& query) override;
  boost::asio::awaitable<result<nlohmann::json>> analysis(const analysis_query& query) override;
  // Its fixes' epochs and sigmas per station; no state changes, no fused track.
  boost::asio::awaitable<result<service::availability_inputs>> availability_inputs(
      const availability_query& query) override;
  boost::asio::awaitable<result<std::vector<service::fix>>> fixes_since(std::string_view station,
                                                                        std::int64_t since_seq,
                                                                        std::size_t limit) override;
  service::fix_hub& hub() override { return hub_; }
  std::string crs() override { return "EPSG:4549"; }
  std::string extra_metrics() override;

  // Gyro calibrations: a test double that calibrates at once (the state does not change), each
  // {"id", "station", "runs", "by", "accepted", "accepted_by"}.
  boost::asio::awaitable<result<std::string>> start_gyro_calibration(
      const std::string& station, int runs, const std::string& role,
      const std::string& actor) override;
  boost::asio::awaitable<result<nlohmann::json>> gyro_calibrations(
      const std::string& station) override;
  boost::asio::awaitable<result<nlohmann::json>> accept_gyro_calibration(
      const std::string& station, std::int64_t id, const std::string& actor) override;

  // The last command the backend was given (to check role and actor).
  command_request last_command();

 private:
  struct station_data {
    std::string state = "idle";
    bool automatic = false;
    std::string target;
    std::vector<service::station_event> events;
  };
  result<nlohmann::json> validate_points(const nlohmann::json& list, bool need_coordinates);
  bool has_target_locked(const std::string& id) const;

  service::fix_hub hub_;
  mutable std::mutex mutex_;
  bool database_up_ = true;
  std::map<std::string, station_data, std::less<>> stations_;
  nlohmann::json control_points_;
  nlohmann::json targets_;
  std::map<std::string, nlohmann::json, std::less<>> versions_;  // kind -> array
  nlohmann::json calibrations_ = nlohmann::json::array();
  std::vector<service::fix> database_;
  std::vector<service::target_fix> target_track_;
  std::vector<service::setup_record> setups_;
  command_request last_command_;
  std::size_t fixes_since_calls_ = 0;
};

}  // namespace gyrorts::api::testing

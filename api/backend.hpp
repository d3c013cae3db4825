// backend.hpp: the interface the api calls into the service (node manager + store), and its types.
#pragma once

#include "drivers/instrument.hpp"
#include "geo/types.hpp"
#include "service/analysis/availability.hpp"
#include "service/errors.hpp"
#include "service/fix.hpp"
#include "service/mqtt/mqtt_stats.hpp"
#include "service/setup_record.hpp"
#include "service/station_event.hpp"
#include "service/target_fix.hpp"

#include <boost/asio/awaitable.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::service {
class fix_hub;
}

namespace gyrorts::api {

using service::result;
using time_point = std::chrono::system_clock::time_point;

// One station as GET /stations and GET /stations/{id} show it.
struct station_view {
  std::string id;
  std::string state;                            // service::to_string(station_state)
  bool automatic = false;                       // automatic mode on
  std::string target;                           // the target searched or tracked now, or empty
  std::optional<service::setup_record> setup;   // the current set-up, if any
  std::optional<service::fix> last_fix;         // the last fix published, if any
  std::optional<drivers::identity> instrument;  // empty while never connected
  // The optional functions in use (configured, or found at connect); empty while never connected.
  std::optional<drivers::capabilities> capabilities;
  std::string attention;  // what only a person can give the station now, or empty
  // While calibrating_gyro: {"runs", "done", "by", "started"}; null otherwise.
  nlohmann::json calibration;
};

struct health_view {
  bool database_up = false;
  std::size_t db_queue_depth = 0;      // fixes waiting to be written (journal + batch)
  std::vector<station_view> stations;  // only id and state are used by /health
};

// GET /tracks. The api validates the syntax (400) and ranges (422); the backend answers from the
// store (oldest first, at most `limit`).
struct track_query {
  std::string target;                  // required
  std::optional<std::string> station;  // optional filter
  std::optional<time_point> from, to;  // inclusive bounds on the measurement epoch
  std::size_t limit = 1000;
};

// GET /analysis: statistics of a target's fixes against a ground truth (docs/method.md, Eq. 21-24).
struct analysis_query {
  std::string target;
  std::optional<geo::grid_point> truth;  // all three given, or none (backend: configured truth)
  std::optional<time_point> from, to;
};

// GET /targets/{id}/availability: what the availability of a target is computed from.
struct availability_query {
  std::string target;
  std::optional<time_point> from, to;
};

// POST /stations/{id}/commands.
struct command_request {
  std::string station;
  std::string command;  // level, orient, search_control_point, accept, refuse, register,
                        // search_target, track, stop, auto, manual, moved, reset
  std::optional<std::string> target;  // search_target
  nlohmann::json body;                // the whole request body (an object), for extra arguments
  std::string role;                   // "operator"
  std::string actor;                  // the token's name (never the token itself)
};

// Thread-safety: every member may be called from any of the api's threads concurrently.
// Failures are values (service::failure with a service::errc, or any other category); the api maps
// them to HTTP with api::to_http(). Exceptions become 500 and are logged.
class backend {
 public:
  virtual ~backend() = default;

  virtual health_view health() = 0;
  virtual std::vector<station_view> stations() = 0;
  // errc::unknown_station
  virtual result<station_view> station(std::string_view id) = 0;
  // Newest last, at most `limit`. errc::unknown_station, errc::db_unavailable
  virtual boost::asio::awaitable<result<std::vector<service::station_event>>> station_events(
      std::string_view id, std::size_t limit) = 0;

  // Gives an instruction to a station; answers with the state after it (as named by to_string).
  // errc::unknown_station, errc::invalid_in_state (message names the current state),
  // errc::invalid_value (unknown command, unknown target), errc::unknown_target.
  virtual boost::asio::awaitable<result<std::string>> command(const command_request& request) = 0;

  // The configured control points / targets as JSON arrays (same shape as their config keys).
  virtual nlohmann::json control_points() = 0;
  virtual nlohmann::json targets() = 0;
  // Replace them; the backend validates (errc::invalid_value naming the JSON pointer, or
  // errc::malformed for wrong types) and stores the list as a new version by `actor` (the token's
  // name) before it answers; with no database, or the database down, nothing changes
  // (errc::db_unavailable). On success returns the new list.
  virtual boost::asio::awaitable<result<nlohmann::json>> put_control_points(
      const nlohmann::json& list, const std::string& actor) = 0;
  virtual boost::asio::awaitable<result<nlohmann::json>> put_targets(const nlohmann::json& list,
                                                                     const std::string& actor) = 0;
  // The stored versions of a list (`kind`: "control_points" or "targets"), oldest first, each
  // {"version", "at", "by", "source", "changes", "<kind>": [...]}. errc::db_unavailable
  virtual boost::asio::awaitable<result<nlohmann::json>> list_history(std::string kind) = 0;

  // Set-ups, oldest first; all stations when `station` is empty. errc::unknown_station
  virtual boost::asio::awaitable<result<std::vector<service::setup_record>>> setups(
      std::optional<std::string> station) = 0;

  // errc::unknown_target, errc::db_unavailable
  virtual boost::asio::awaitable<result<std::vector<service::fix>>> tracks(
      const track_query& query) = 0;
  // The fused track of query.target (query.station unused), oldest first.
  // errc::unknown_target, errc::db_unavailable
  virtual boost::asio::awaitable<result<std::vector<service::target_fix>>> target_track(
      const track_query& query) = 0;

  // {"target","n","rmse":{"northing","easting","height","3d"},"relative_rmse","distance",
  //  "ellipse":{"major","minor","azimuth"},"gyro_error_arcsec"}.
  // errc::unknown_target, errc::invalid_value (no truth given nor configured), db_unavailable
  virtual boost::asio::awaitable<result<nlohmann::json>> analysis(const analysis_query& query) = 0;

  // The epochs and sigmas of every station's fixes of query.target and of its fused track, and
  // the stations' state changes (service/analysis/availability.hpp).
  // errc::unknown_target, errc::db_unavailable
  virtual boost::asio::awaitable<result<service::availability_inputs>> availability_inputs(
      const availability_query& query) = 0;

  // For `since` replay when the hub's memory no longer reaches back: the fixes of `station` with
  // seq > since_seq, oldest first, at most `limit` (from the store). errc::unknown_station
  virtual boost::asio::awaitable<result<std::vector<service::fix>>> fixes_since(
      std::string_view station, std::int64_t since_seq, std::size_t limit) = 0;

  // The hub the stations publish to (the stream subscribes here).
  virtual service::fix_hub& hub() = 0;

  // The CRS GeoJSON coordinates are in (the configured one, e.g. "EPSG:4549").
  virtual std::string crs() = 0;

  // Extra Prometheus text appended to /metrics (the api writes its own, the hub's and health's).
  virtual std::string extra_metrics() { return {}; }

  // The MQTT output's figures for /metrics; nothing when the service has no MQTT output.
  virtual std::optional<service::mqtt::mqtt_stats> mqtt_stats() { return std::nullopt; }

  // Gyro calibrations of a station (docs/method.md). Start one of `runs` north seeks: the state
  // after it (errc::unknown_station, errc::invalid_in_state naming why, errc::invalid_value,
  // errc::db_unavailable). List them, oldest first, as JSON objects. Accept one by its id: it
  // becomes its instrument's constant (errc::unknown_id, errc::invalid_in_state when already
  // accepted or failing the outlier test, errc::db_unavailable). Without an implementation:
  // db_unavailable.
  virtual boost::asio::awaitable<result<std::string>> start_gyro_calibration(
      const std::string& station, int runs, const std::string& role, const std::string& actor) {
    (void)station, (void)runs, (void)role, (void)actor;
    co_return service::failure(service::errc::db_unavailable, "no gyro calibrations here");
  }
  virtual boost::asio::awaitable<result<nlohmann::json>> gyro_calibrations(
      const std::string& station) {
    (void)station;
    co_return service::failure(service::errc::db_unavailable, "no gyro calibrations here");
  }
  virtual boost::asio::awaitable<result<nlohmann::json>> accept_gyro_calibration(
      const std::string& station, std::int64_t id, const std::string& actor) {
    (void)station, (void)id, (void)actor;
    co_return service::failure(service::errc::db_unavailable, "no gyro calibrations here");
  }
};

}  // namespace gyrorts::api

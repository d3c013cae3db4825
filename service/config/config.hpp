// config.hpp: the service configuration (one JSON file), validated at start.
#pragma once

#include "drivers/json/field_error.hpp"
#include "drivers/json/site.hpp"
#include "drivers/mqtt/broker_url.hpp"
#include "service/fusion/fusion_params.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace gyrorts::service {

// A configuration error names the key (a JSON pointer such as /stations/0/instrument/port): the
// same error as every JSON document's (drivers::field_error).
using config_error = drivers::field_error;

// The site block, read by the one site reader (drivers/json/site.hpp) that scenes use too.
using site_config = drivers::site_config;

struct point_sigma {
  double northing = 0.0;
  double easting = 0.0;
  double height = 0.0;
};

struct control_point_config {
  std::string id;
  double northing = 0.0;
  double easting = 0.0;
  double height = 0.0;
  point_sigma sigma;
  double prism_constant = 0.0;    // m
  double reflector_height = 0.0;  // m above the mark
};

// Where a target is expected: a corridor along the face (the shearer's conveyor line) with a
// half-width and a height band, and the distance band from the station.
struct target_region {
  double from_northing = 0.0, from_easting = 0.0;
  double to_northing = 0.0, to_easting = 0.0;
  double half_width = 5.0;
  double min_height = -1e9, max_height = 1e9;
  // "station": the corridor moves with the station's set-ups (the support carrying the station
  // advances with the face; docs/configuration.md, "Corridors that follow the face"); "fixed":
  // it stays in grid coordinates.
  std::string follows = "station";
};

struct target_config {
  std::string id;
  double prism_constant = 0.0;
  double reflector_height = 0.0;
  target_region region;
  // Expected position to point at for the first search (defaults to the middle of the corridor).
  std::optional<double> expected_northing, expected_easting, expected_height;
};

// How long the service waits for each kind of instrument operation: one key per operation
// (instrument.<name>_timeout_ms), read through instrument_timeout_keys(); docs/configuration.md
// lists the same table.
struct instrument_timeouts {
  std::chrono::milliseconds request{3000};        // settings, queries, starting a measurement
  std::chrono::milliseconds measure{10000};       // one measurement's reply
  std::chrono::milliseconds search{30000};        // ATR search, fine adjust, positioning, lock-in
  std::chrono::milliseconds power_search{60000};  // one PowerSearch sweep
  std::chrono::milliseconds levelling{180000};    // a whole levelling (started, then polled)
  std::chrono::milliseconds north_seek{600000};   // a whole gyro north seek (started, then polled)
};

struct instrument_timeout_key {
  const char* key;  // under stations[].instrument
  std::chrono::milliseconds instrument_timeouts::*field;
};
std::span<const instrument_timeout_key> instrument_timeout_keys();

struct instrument_config {
  std::string transport = "tcp";  // "tcp" or "serial"
  std::string host = "127.0.0.1";
  std::uint16_t port = 7201;
  std::string device;  // serial device
  unsigned baud = 115200;
  std::string parity = "none";            // none, even, odd
  std::chrono::milliseconds latency{20};  // reply latency subtracted when no instrument time
  std::optional<std::chrono::milliseconds> tracking_latency;  // in tracking; unset: latency
  instrument_timeouts timeouts;
  double angle_sigma_arcsec = 0.5;
  double distance_sigma_mm = 0.6;
  double distance_sigma_ppm = 1.0;
  double compensator_range_arcsec = 240.0;
  // The link's trace file (docs/geocom.md, "Trace"); empty: none. load_config resolves a relative
  // path against the configuration file's folder.
  std::string trace;
  std::uint64_t trace_max_bytes = 16 * 1024 * 1024;  // then the file becomes FILE.1
};

// How a set-up after the first orients (docs/configuration.md, "stations[].resetup"): by free
// station on the control points without a north seek when they suffice, with the gyro's north
// seek on a schedule as a check.
struct resetup_config {
  std::string north_seek = "when_needed";  // "when_needed" or "always"
  int gyro_check_every_setups = 0;         // > 0: every N-th set-up runs the gyro; 0: never
  double gyro_check_every_hours = 0.0;     // > 0: a north seek when the last is this old; 0: never
};

struct station_config {
  std::string id;
  instrument_config instrument;
  double approx_northing = 0.0, approx_easting = 0.0, approx_height = 0.0;
  double approx_tolerance = 5.0;  // m: how far the real station may be from the approximate one
  double instrument_height = 0.0;
  double gyro_constant_arcsec = 0.0;
  double gyro_sigma_arcsec = 90.0;
  std::vector<std::string> control_points;  // ids, in the order to observe
  std::vector<std::string> targets;         // ids, tracked in turn
  std::string setup_method = "backsight";   // "backsight" or "free_station"
  // The instrument's optional functions: "geocom-extension" (the vendor RPCs), "none" /
  // "compensator" (absent), or "auto" (asked at connect).
  std::string gyro = "auto";          // "auto", "geocom-extension" or "none"
  std::string levelling = "auto";     // "auto", "geocom-extension" or "compensator"
  double search_window_deg = 4.0;     // full width of the configured search window
  double reacquire_window_deg = 1.0;  // window around the Kalman prediction
  double rate_hz = 3.0;
  bool automatic = true;
  double tilt_jump_arcsec = 60.0;   // a tilt change beyond this while tracking: the support moved
  double distance_tolerance = 0.5;  // m: control point distance check
  double direction_tolerance_deg = 2.0;    // control point direction check
  std::chrono::seconds track_duration{0};  // >0: track each target this long, then the next
  int max_control_point_failures = 5;
  double kalman_process_noise = 0.5;  // m/s^2
  // In a waiting state, how often the station checks that the instrument still answers (0: never).
  std::chrono::milliseconds link_check{5000};
  resetup_config resetup;
};

struct token_config {
  std::string token;
  std::string role;  // "viewer" or "operator"
  std::string name;
};

struct database_config {
  std::string url;  // empty: no persistence (the journal still keeps every fix)
  std::string journal_dir = ".local/journal";  // relative: to the config file's folder
  std::size_t batch_rows = 500;
  std::chrono::milliseconds batch_interval{100};
  std::size_t queue_capacity = 100000;
};

struct api_config {
  std::string listen = "127.0.0.1:8080";
  std::vector<token_config> tokens;
  bool allow_anonymous_reads = false;
  // With allow_anonymous_reads, also when listening on an address beyond loopback (0.0.0.0).
  bool anonymous_reads_beyond_loopback = false;
  std::string dashboard_dir;  // empty: the built-in api/dashboard of the source tree
  std::size_t max_body_bytes = 1 << 20;
  std::size_t max_connections = 512;
  // Server and stream limits (docs/configuration.md, "api server limits").
  std::size_t max_header_bytes = 16 * 1024;
  std::chrono::milliseconds request_timeout{10000};
  std::chrono::milliseconds idle_timeout{60000};
  std::chrono::milliseconds handler_timeout{30000};
  std::chrono::milliseconds stream_write_timeout{10000};
  std::chrono::milliseconds stream_idle_timeout{60000};
  std::size_t stream_send_buffer_bytes = 0;
  std::size_t stream_queue = 1024;
  // The replay memory per station (docs/configuration.md): a count of fixes (0: not given) and a
  // span of measurement epochs (0: none). Neither key given: the span alone; replay_memory alone:
  // the count alone, as before the span; both: both apply, the tighter wins.
  std::size_t replay_memory = 0;
  std::chrono::seconds replay_memory_seconds{300};
  std::size_t stream_replay_limit = 100000;
  std::size_t max_track_limit = 100000;
  std::size_t max_event_limit = 10000;
};

// The MQTT output (docs/mqtt.md); no `mqtt` block: none.
struct mqtt_config {
  std::string url;  // mqtt://HOST:PORT or mqtts://HOST:PORT
  drivers::mqtt::broker_url broker;
  std::string ca_file;    // mqtts only; empty: the system's CA certificates
  std::string client_id;  // fixed (the session persists); default gyrorts-{site.id}
  std::string username;   // also $GYRORTS_MQTT_USERNAME, which wins
  std::string password;   // also $GYRORTS_MQTT_PASSWORD, which wins
  std::string topic_prefix = "gyrorts";
  int qos = 1;  // 0 or 1
  int keepalive_s = 30;
  std::size_t outbox_size = 10000;  // messages waiting for the broker; then the oldest goes
};

// The fused tracks (docs/configuration.md, "fusion"): a target tracked by two stations or more
// gets one track from all their fixes.
struct fusion_config {
  bool enabled = true;
  fusion::fusion_params params;
};

struct service_config {
  site_config site;
  database_config database;
  api_config api;
  std::optional<mqtt_config> mqtt;
  fusion_config fusion;
  std::vector<control_point_config> control_points;
  std::vector<target_config> targets;
  std::vector<station_config> stations;

  const control_point_config* find_control_point(std::string_view id) const;
  const target_config* find_target(std::string_view id) const;
  // The targets in the `targets` lists of two stations or more (fused when fusion is enabled).
  std::vector<std::string> shared_targets() const;
};

// Parses and validates; throws config_error naming the key on any problem.
service_config parse_config(const nlohmann::json& document);
// Reads the file at `path`; the relative paths in it (database.journal_dir, its default included,
// api.dashboard_dir and each station's instrument.trace) are taken relative to the file's folder,
// wherever the service is started.
service_config load_config(const std::string& path);
// Makes the relative paths of `config` relative to `folder` (absolute when `folder` is).
void resolve_paths(service_config& config, const std::filesystem::path& folder);

// Validated parsing of the two lists that the API can replace at run time.
std::vector<control_point_config> parse_control_points(const nlohmann::json& list,
                                                       const std::string& key);
std::vector<target_config> parse_targets(const nlohmann::json& list, const std::string& key);
// Replaces the link of `instrument` (the keys transport, host, port, device, baud, parity of
// `link`, with the file's limits; the rest keeps its value); a config_error names `key` + the key.
void override_link(instrument_config& instrument, const nlohmann::json& link,
                   const std::string& key);
nlohmann::json to_json(const control_point_config& cp);
nlohmann::json to_json(const target_config& target);

}  // namespace gyrorts::service

// queries.hpp: the reads behind the API and the analysis: tracks (also as GeoJSON), set-ups,
// events, analysis inputs and the fixes since a seq, on a connection of their own.
#pragma once

#include "service/analysis/availability.hpp"
#include "service/fix.hpp"
#include "service/setup_record.hpp"
#include "service/station_event.hpp"
#include "service/store/store_error.hpp"
#include "service/target_fix.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::service::store {

using time_point = std::chrono::system_clock::time_point;

// Fixes of one target, optionally of one station, with from <= measured_at <= to; oldest first
// (by measured_at, then station and seq), at most `limit`.
struct track_query {
  std::string target;
  std::optional<std::string> station;
  std::optional<time_point> from, to;
  std::size_t limit = 1000;
};

// Synchronous and blocking: call it off the I/O threads. Thread-safe (one connection behind a
// mutex, reconnected when it broke). A database that cannot be reached throws db_unavailable;
// other failures throw pqxx exceptions.
class query_client {
 public:
  explicit query_client(std::string db_url);
  ~query_client();
  query_client(const query_client&) = delete;
  query_client& operator=(const query_client&) = delete;

  std::vector<service::fix> track(const track_query& q);
  // The fused track of q.target (q.station is not used), oldest first.
  std::vector<service::target_fix> target_track(const track_query& q);
  // A GeoJSON FeatureCollection (text) of the same fixes, built by ST_AsGeoJSON: Point
  // [easting, northing, height] in the stored CRS (named in "crs" as EPSG:srid when it has one);
  // properties station, target, seq, setup_id, measured_at (ISO 8601), northing, easting, height,
  // sigma_northing, sigma_easting, sigma_height (m), quality. Fixes whose coordinates are not
  // finite are left out (GeoJSON has no NaN).
  std::string track_geojson(const track_query& q);
  // Every fix of `target` in [from, to], oldest first: the analysis inputs (no limit).
  std::vector<service::fix> analysis_fixes(const std::string& target,
                                           std::optional<time_point> from = std::nullopt,
                                           std::optional<time_point> to = std::nullopt);
  // What the availability of `target` needs over [from, to]: per station with a fix of it, the
  // epochs and horizontal sigmas of those fixes and its state changes up to `to` (all before
  // `from` too: the state at `from`); the fused track's epochs and sigmas.
  service::availability_inputs availability_inputs(const std::string& target,
                                                   std::optional<time_point> from = std::nullopt,
                                                   std::optional<time_point> to = std::nullopt);
  // Fixes of `station` with seq > since_seq, by seq, at most `limit` (WebSocket replay).
  std::vector<service::fix> fixes_since(const std::string& station, std::int64_t since_seq,
                                        std::size_t limit);
  // Set-ups oldest first (all stations when `station` is empty), at most `limit`.
  std::vector<service::setup_record> setups(const std::optional<std::string>& station,
                                            std::size_t limit = 10000);
  // The stored set-up of `station` with the highest id (none: nullopt).
  std::optional<service::setup_record> last_setup(const std::string& station);
  // The latest `limit` events of `station` with from <= t <= to, newest last.
  std::vector<service::station_event> events(const std::string& station, std::size_t limit,
                                             std::optional<time_point> from = std::nullopt,
                                             std::optional<time_point> to = std::nullopt);
  // The highest stored seq of `station`, 0 when none.
  std::int64_t max_seq(const std::string& station);

 private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

}  // namespace gyrorts::service::store

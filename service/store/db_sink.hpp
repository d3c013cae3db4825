// db_sink.hpp: writes batches of fixes (COPY into a temporary staging table, then INSERT ... ON
// CONFLICT DO NOTHING), events and set-ups in one transaction on one connection.
#pragma once

#include "service/fix.hpp"
#include "service/setup_record.hpp"
#include "service/station_event.hpp"
#include "service/target_fix.hpp"

#include <pqxx/pqxx>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace gyrorts::service::store {

struct batch_result {
  std::uint64_t fixes_inserted = 0;
  std::uint64_t fixes_ignored = 0;  // already stored (same station and seq)
  std::uint64_t events_inserted = 0;
  std::uint64_t setups_inserted = 0;
  std::uint64_t track_fixes_inserted = 0;  // fused tracks' fixes
};

// The SRID of fixes.geom (0 when the column has none yet).
int fixes_srid(pqxx::connection& c);

// Makes fixes.geom a geometry(PointZ, srid), under the schema advisory lock: changes it when it
// has no SRID yet, or when the table is empty; throws std::runtime_error naming both SRIDs when
// fixes are already stored in another one. srid 0 leaves the column as it is. Then (re)creates the
// views fixes_grid (fixes.geom) and fixes_geographic (longitude, latitude, ellipsoidal height as a
// geometry(PointZ, geographic_srid); no SRID when 0) when they are missing or in other SRIDs.
void ensure_fixes_layout(pqxx::connection& c, int srid, int geographic_srid);

// A stored fix whose geodetic columns are NULL (stored before they existed), and their values.
struct geodetic_row {
  std::string station;
  std::int64_t seq = 0;
  geo::grid_point position;
  service::geodetic_position geodetic;
};
// Up to `limit` such fixes, by station and seq.
std::vector<geodetic_row> fixes_without_geodetic(pqxx::connection& c, std::size_t limit);
// Stores the finite geodetic values of `rows` (one transaction); the number of rows updated.
std::size_t store_geodetic(pqxx::connection& c, std::span<const geodetic_row> rows);

// Strings go into PostgreSQL text: a NUL byte or invalid UTF-8 (e.g. a raw instrument reply in an
// event's reason) would make the whole batch fail, so those bytes become U+FFFD.
std::string valid_utf8(std::string_view s);

class db_sink {
 public:
  // Creates the staging table and prepares the statements on `c` (which must outlive the sink).
  db_sink(pqxx::connection& c, int srid);

  // One transaction; throws pqxx exceptions (the caller keeps the batch and retries later).
  batch_result write(std::span<const service::fix> fixes,
                     std::span<const service::station_event> events = {},
                     std::span<const service::setup_record> setups = {},
                     std::span<const service::target_fix> tracks = {});

 private:
  pqxx::connection& c_;
};

}  // namespace gyrorts::service::store

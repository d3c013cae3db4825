// db_sink.cpp: the staging COPY of fixes, the de-duplicating INSERT, and event/set-up inserts.
#include "service/store/db_sink.hpp"

#include "service/store/pg_util.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace gyrorts::service::store {

namespace {

constexpr std::size_t staging_columns = 21;
const std::array<std::string, staging_columns> staging_names{"station",
                                                             "target",
                                                             "setup_id",
                                                             "seq",
                                                             "measured_us",
                                                             "received_us",
                                                             "hz",
                                                             "v",
                                                             "slope",
                                                             "northing",
                                                             "easting",
                                                             "height",
                                                             "covariance",
                                                             "velocity",
                                                             "smoothed_northing",
                                                             "smoothed_easting",
                                                             "smoothed_height",
                                                             "quality",
                                                             "latitude",
                                                             "longitude",
                                                             "ellipsoidal_height"};

template <std::size_t... I>
auto tie_all(std::array<std::string, staging_columns>& a, std::index_sequence<I...>) {
  return std::tie(a[I]...);
}

const char* event_kind(service::station_event::kind k) {
  switch (k) {
    case service::station_event::kind::state_change:
      return "state_change";
    case service::station_event::kind::command:
      return "command";
    case service::station_event::kind::fault:
      return "fault";
    case service::station_event::kind::alert:
      return "alert";
  }
  return "fault";
}

// A PostgreSQL text[] literal: each element quoted, '"' and '\\' escaped.
std::string text_array(const std::vector<std::string>& items) {
  std::string out = "{";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ',';
    out += '"';
    for (const char c : items[i]) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    out += '"';
  }
  return out + "}";
}

bool plain_ascii(std::string_view s) {
  for (const char ch : s) {
    const auto b = static_cast<unsigned char>(ch);
    if (b == 0 || b >= 0x80) return false;
  }
  return true;
}

}  // namespace

std::string valid_utf8(std::string_view s) {
  if (plain_ascii(s)) return std::string(s);
  std::string out;
  std::size_t i = 0;
  const auto byte = [&](std::size_t k) {
    return static_cast<unsigned char>(s[k]);
  };
  while (i < s.size()) {
    const unsigned char b = byte(i);
    std::size_t n = 0;
    if (b >= 0x01 && b < 0x80)
      n = 1;
    else if (b >= 0xC2 && b <= 0xDF)
      n = 2;
    else if (b >= 0xE0 && b <= 0xEF)
      n = 3;
    else if (b >= 0xF0 && b <= 0xF4)
      n = 4;
    bool ok = n > 0 && i + n <= s.size();
    for (std::size_t k = 1; ok && k < n; ++k) ok = (byte(i + k) & 0xC0) == 0x80;
    if (ok && n == 3) {  // no overlongs, no surrogates
      const unsigned char c1 = byte(i + 1);
      ok = !(b == 0xE0 && c1 < 0xA0) && !(b == 0xED && c1 >= 0xA0);
    }
    if (ok && n == 4) {  // no overlongs, nothing beyond U+10FFFF
      const unsigned char c1 = byte(i + 1);
      ok = !(b == 0xF0 && c1 < 0x90) && !(b == 0xF4 && c1 >= 0x90);
    }
    if (ok) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      out += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return out;
}

int fixes_srid(pqxx::connection& c) {
  pqxx::nontransaction tx(c);
  const auto r = tx.exec(
      "SELECT srid FROM geometry_columns WHERE f_table_schema = current_schema()"
      " AND f_table_name = 'fixes' AND f_geometry_column = 'geom'");
  if (r.empty()) throw std::runtime_error("no fixes.geom column: run `gyrorts migrate` first");
  return r[0][0].as<int>();
}

namespace {

// The SRID of each view's geom, by view name (absent when the view does not exist).
std::map<std::string, int> view_srids(pqxx::transaction_base& tx) {
  std::map<std::string, int> out;
  for (const auto& row :
       tx.exec("SELECT f_table_name, srid FROM geometry_columns WHERE f_table_schema = "
               "current_schema() AND f_table_name IN ('fixes_grid', 'fixes_geographic')"))
    out[row[0].as<std::string>()] = row[1].as<int>();
  return out;
}

std::string point_type(int srid) {
  return srid > 0 ? "geometry(PointZ, " + std::to_string(srid) + ")" : "geometry(PointZ)";
}

// The columns both views share: the fix's identity, time, both positions, sigmas and quality.
constexpr const char* view_columns =
    "station, seq, target, setup_id, measured_at, northing, easting, height, latitude, longitude,"
    " ellipsoidal_height, sqrt(greatest(covariance[1], 0)) AS sigma_northing,"
    " sqrt(greatest(covariance[5], 0)) AS sigma_easting,"
    " sqrt(greatest(covariance[9], 0)) AS sigma_height, quality";

void create_views(pqxx::transaction_base& tx, int geographic_srid) {
  tx.exec(std::string("CREATE VIEW fixes_grid AS SELECT ") + view_columns + ", geom FROM fixes");
  tx.exec(std::string("CREATE VIEW fixes_geographic AS SELECT ") + view_columns +
          ", ST_SetSRID(ST_MakePoint(longitude, latitude, ellipsoidal_height), " +
          std::to_string(geographic_srid) + ")::" + point_type(geographic_srid) +
          " AS geom FROM fixes WHERE latitude IS NOT NULL AND longitude IS NOT NULL"
          " AND ellipsoidal_height IS NOT NULL");
  tx.exec(
      "COMMENT ON VIEW fixes_grid IS 'fixes, geom: x = easting, y = northing, z = height in the "
      "site grid'");
  tx.exec(
      "COMMENT ON VIEW fixes_geographic IS 'fixes, geom: x = longitude, y = latitude (deg), z = "
      "ellipsoidal height (m) in the geographic CRS of the site grid'");
}

}  // namespace

void ensure_fixes_layout(pqxx::connection& c, int srid, int geographic_srid) {
  const auto current_srid = [](pqxx::transaction_base& tx) {
    return tx
        .exec(
            "SELECT srid FROM geometry_columns WHERE f_table_schema = "
            "current_schema() AND f_table_name = 'fixes' AND f_geometry_column = 'geom'")[0][0]
        .as<int>();
  };
  {
    pqxx::read_transaction tx(c);
    const int current = current_srid(tx);
    const auto views = view_srids(tx);
    const int grid = srid == 0 ? current : srid;
    const auto has = [&](const char* name, int want) {
      const auto it = views.find(name);
      return it != views.end() && it->second == want;
    };
    if (current == grid && has("fixes_grid", grid) && has("fixes_geographic", geographic_srid))
      return;
  }
  pqxx::work tx(c);
  tx.exec_params("SELECT pg_advisory_xact_lock($1)", schema_lock_key);
  const int current = current_srid(tx);
  tx.exec("DROP VIEW IF EXISTS fixes_grid");
  tx.exec("DROP VIEW IF EXISTS fixes_geographic");
  if (srid != 0 && current != srid) {
    const bool empty = tx.exec("SELECT NOT EXISTS (SELECT 1 FROM fixes)")[0][0].as<bool>();
    if (current != 0 && !empty)
      throw std::runtime_error("fixes are stored in SRID " + std::to_string(current) +
                               " but the configuration asks for SRID " + std::to_string(srid) +
                               ": the CRS of a site with stored fixes cannot change");
    const std::string s = std::to_string(srid);
    tx.exec("ALTER TABLE fixes ALTER COLUMN geom TYPE geometry(PointZ, " + s +
            ") USING ST_SetSRID(geom, " + s + ")");
  }
  create_views(tx, geographic_srid);
  tx.commit();
}

std::vector<geodetic_row> fixes_without_geodetic(pqxx::connection& c, std::size_t limit) {
  pqxx::read_transaction tx(c);
  std::vector<geodetic_row> out;
  for (const auto& r :
       tx.exec("SELECT station, seq, northing, easting, height FROM fixes WHERE latitude IS NULL"
               " ORDER BY station, seq LIMIT " +
               std::to_string(limit))) {
    geodetic_row row;
    row.station = r[0].as<std::string>();
    row.seq = r[1].as<std::int64_t>();
    row.position = {r[2].as<double>(), r[3].as<double>(), r[4].as<double>()};
    out.push_back(std::move(row));
  }
  return out;
}

std::size_t store_geodetic(pqxx::connection& c, std::span<const geodetic_row> rows) {
  pqxx::work tx(c);
  std::size_t updated = 0;
  for (const auto& r : rows) {
    const auto& g = r.geodetic;
    if (!std::isfinite(g.latitude) || !std::isfinite(g.longitude) ||
        !std::isfinite(g.ellipsoidal_height))
      continue;
    updated += static_cast<std::size_t>(
        tx.exec_params("UPDATE fixes SET latitude = $3::float8, longitude = $4::float8,"
                       " ellipsoidal_height = $5::float8 WHERE station = $1 AND seq = $2"
                       " AND latitude IS NULL",
                       r.station, r.seq, format_double(g.latitude), format_double(g.longitude),
                       format_double(g.ellipsoidal_height))
            .affected_rows());
  }
  tx.commit();
  return updated;
}

db_sink::db_sink(pqxx::connection& c, int srid) : c_(c) {
  {
    pqxx::nontransaction tx(c_);
    tx.exec(
        "CREATE TEMPORARY TABLE IF NOT EXISTS fixes_staging ("
        " station text, target text, setup_id bigint, seq bigint, measured_us bigint,"
        " received_us bigint, hz float8, v float8, slope float8, northing float8, easting float8,"
        " height float8, covariance float8[], velocity float8[], smoothed_northing float8,"
        " smoothed_easting float8, smoothed_height float8, quality bigint, latitude float8,"
        " longitude float8, ellipsoidal_height float8)"
        " ON COMMIT DELETE ROWS");
  }
  c_.prepare("gyrorts_fixes_from_staging",
             "INSERT INTO fixes (station, target, setup_id, seq, measured_at, received_at, hz, v,"
             " slope, northing, easting, height, covariance, velocity, smoothed_northing,"
             " smoothed_easting, smoothed_height, quality, latitude, longitude, ellipsoidal_height,"
             " geom)"
             " SELECT station, target, setup_id, seq, " +
                 micros_to_timestamptz("measured_us") + ", " +
                 micros_to_timestamptz("received_us") +
                 ", hz, v, slope, northing, easting, height, covariance, velocity,"
                 " smoothed_northing, smoothed_easting, smoothed_height, quality,"
                 // Not known (NaN): NULL, for the writer to fill in.
                 " NULLIF(latitude, 'NaN'), NULLIF(longitude, 'NaN'),"
                 " NULLIF(ellipsoidal_height, 'NaN'), ST_SetSRID(ST_MakePoint(easting, northing, "
                 "height), " +
                 std::to_string(srid) +
                 ") FROM fixes_staging"
                 " ON CONFLICT (station, seq) DO NOTHING");
  c_.prepare("gyrorts_insert_event",
             "INSERT INTO events (station, t, kind, from_state, state, reason, role) VALUES ($1, " +
                 micros_to_timestamptz("$2::bigint") +
                 ", $3, $4, $5, $6, $7) ON CONFLICT DO NOTHING");
  c_.prepare(
      "gyrorts_insert_setup",
      "INSERT INTO setups (station, id, t, northing, easting, height, omega, convergence,"
      " gyro_constant, covariance, method, residuals, sigma0, quality, face,"
      " control_points_version, gyro_calibration) VALUES ($1, $2, " +
          micros_to_timestamptz("$3::bigint") +
          ", $4, $5, $6, $7, $8, $9, $10::float8[], $11, $12::jsonb, $13, $14, $15::jsonb,"
          " NULLIF($16::bigint, 0), NULLIF($17::bigint, 0))"
          // A later copy of a set-up (its corridors given again) replaces the face it stored.
          " ON CONFLICT (station, id) DO UPDATE SET face = EXCLUDED.face"
          " WHERE coalesce((EXCLUDED.face->>'revision')::int, 0)"
          " > coalesce((setups.face->>'revision')::int, 0)");
  c_.prepare("gyrorts_insert_track_fix",
             "INSERT INTO target_track (target, t, updated_by, seq, northing, easting, height,"
             " latitude, longitude, ellipsoidal_height, covariance, velocity, stations, geom)"
             " VALUES ($1, " +
                 micros_to_timestamptz("$2::bigint") +
                 ", $3, $4, $5::float8, $6::float8, $7::float8,"
                 // Not known (NaN): NULL.
                 " NULLIF($8::float8, 'NaN'), NULLIF($9::float8, 'NaN'),"
                 " NULLIF($10::float8, 'NaN'), $11::float8[], $12::float8[], $13::text[],"
                 " ST_SetSRID(ST_MakePoint($6::float8, $5::float8, $7::float8), " +
                 std::to_string(srid) + ")) ON CONFLICT DO NOTHING");
}

batch_result db_sink::write(std::span<const service::fix> fixes,
                            std::span<const service::station_event> events,
                            std::span<const service::setup_record> setups,
                            std::span<const service::target_fix> tracks) {
  batch_result out;
  pqxx::work tx(c_);
  if (!fixes.empty()) {
    pqxx::stream_to copy(tx, "fixes_staging", staging_names);
    std::array<std::string, staging_columns> row;
    const auto fields = tie_all(row, std::make_index_sequence<staging_columns>{});
    for (const auto& f : fixes) {
      row[0] = valid_utf8(f.station);
      row[1] = valid_utf8(f.target);
      row[2] = std::to_string(f.setup_id);
      row[3] = std::to_string(f.seq);
      row[4] = std::to_string(to_micros(f.measured_at));
      row[5] = std::to_string(to_micros(f.received_at));
      const double values[] = {f.observation.hz,    f.observation.v,    f.observation.slope,
                               f.position.northing, f.position.easting, f.position.height};
      for (std::size_t i = 0; i < 6; ++i) {
        row[6 + i].clear();
        append_double(row[6 + i], values[i]);
      }
      row[12] = format_double_array(f.covariance);
      row[13] = format_double_array(f.velocity);
      const double smoothed[] = {f.smoothed.northing, f.smoothed.easting, f.smoothed.height};
      for (std::size_t i = 0; i < 3; ++i) {
        row[14 + i].clear();
        append_double(row[14 + i], smoothed[i]);
      }
      row[17] = std::to_string(f.quality);
      const double geodetic[] = {f.geodetic.latitude, f.geodetic.longitude,
                                 f.geodetic.ellipsoidal_height};
      for (std::size_t i = 0; i < 3; ++i) {
        row[18 + i].clear();
        append_double(row[18 + i], geodetic[i]);
      }
      copy << fields;
    }
    copy.complete();
    const pqxx::result r = tx.exec_prepared("gyrorts_fixes_from_staging");
    out.fixes_inserted = static_cast<std::uint64_t>(r.affected_rows());
    out.fixes_ignored = fixes.size() - out.fixes_inserted;
  }
  for (const auto& e : events) {
    const pqxx::result r = tx.exec_prepared(
        "gyrorts_insert_event", valid_utf8(e.station), to_micros(e.t), event_kind(e.type),
        valid_utf8(e.from_state), valid_utf8(e.state), valid_utf8(e.reason), valid_utf8(e.role));
    out.events_inserted += static_cast<std::uint64_t>(r.affected_rows());
  }
  for (const auto& s : setups) {
    std::string residuals = valid_utf8(s.residuals_json);
    if (residuals.empty()) residuals = "[]";
    if (!nlohmann::json::accept(residuals)) residuals = nlohmann::json(residuals).dump();
    std::string face = valid_utf8(s.face_json);
    if (face.empty() || !nlohmann::json::accept(face)) face = "{}";
    const pqxx::result r = tx.exec_prepared(
        "gyrorts_insert_setup", valid_utf8(s.station), s.id, to_micros(s.t),
        format_double(s.northing), format_double(s.easting), format_double(s.height),
        format_double(s.omega), format_double(s.convergence), format_double(s.gyro_constant),
        format_double_array(s.covariance), valid_utf8(s.method), residuals, format_double(s.sigma0),
        valid_utf8(s.quality), face, s.control_points_version, s.gyro_calibration);
    out.setups_inserted += static_cast<std::uint64_t>(r.affected_rows());
  }
  for (const auto& t : tracks) {
    std::vector<std::string> stations;
    for (const auto& s : t.stations) stations.push_back(valid_utf8(s));
    const pqxx::result r = tx.exec_prepared(
        "gyrorts_insert_track_fix", valid_utf8(t.target), to_micros(t.t), valid_utf8(t.updated_by),
        t.seq, format_double(t.position.northing), format_double(t.position.easting),
        format_double(t.position.height), format_double(t.geodetic.latitude),
        format_double(t.geodetic.longitude), format_double(t.geodetic.ellipsoidal_height),
        format_double_array(t.covariance), format_double_array(t.velocity), text_array(stations));
    out.track_fixes_inserted += static_cast<std::uint64_t>(r.affected_rows());
  }
  tx.commit();
  return out;
}

}  // namespace gyrorts::service::store

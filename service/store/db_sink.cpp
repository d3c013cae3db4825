// db_sink.cpp: the staging COPY of fixes, the de-duplicating INSERT, and event/set-up inserts.
#include "service/store/db_sink.hpp"

#include "service/store/pg_util.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace gyrorts::service::store {

namespace {

constexpr std::size_t staging_columns = 18;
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
                                                             "quality"};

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
  }
  return "fault";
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

void ensure_fixes_srid(pqxx::connection& c, int srid) {
  if (srid == 0 || fixes_srid(c) == srid) return;
  pqxx::work tx(c);
  tx.exec_params("SELECT pg_advisory_xact_lock($1)", schema_lock_key);
  const int current = tx.exec(
                            "SELECT srid FROM geometry_columns WHERE f_table_schema = "
                            "current_schema() AND f_table_name = 'fixes' AND f_geometry_column = "
                            "'geom'")[0][0]
                          .as<int>();
  if (current == srid) return;
  const bool empty = tx.exec("SELECT NOT EXISTS (SELECT 1 FROM fixes)")[0][0].as<bool>();
  if (current != 0 && !empty)
    throw std::runtime_error("fixes are stored in SRID " + std::to_string(current) +
                             " but the configuration asks for SRID " + std::to_string(srid) +
                             ": the CRS of a site with stored fixes cannot change");
  const std::string s = std::to_string(srid);
  tx.exec("ALTER TABLE fixes ALTER COLUMN geom TYPE geometry(PointZ, " + s +
          ") USING ST_SetSRID(geom, " + s + ")");
  tx.commit();
}

db_sink::db_sink(pqxx::connection& c, int srid) : c_(c) {
  {
    pqxx::nontransaction tx(c_);
    tx.exec(
        "CREATE TEMPORARY TABLE IF NOT EXISTS fixes_staging ("
        " station text, target text, setup_id bigint, seq bigint, measured_us bigint,"
        " received_us bigint, hz float8, v float8, slope float8, northing float8, easting float8,"
        " height float8, covariance float8[], velocity float8[], smoothed_northing float8,"
        " smoothed_easting float8, smoothed_height float8, quality bigint)"
        " ON COMMIT DELETE ROWS");
  }
  c_.prepare("gyrorts_fixes_from_staging",
             "INSERT INTO fixes (station, target, setup_id, seq, measured_at, received_at, hz, v,"
             " slope, northing, easting, height, covariance, velocity, smoothed_northing,"
             " smoothed_easting, smoothed_height, quality, geom)"
             " SELECT station, target, setup_id, seq, " +
                 micros_to_timestamptz("measured_us") + ", " +
                 micros_to_timestamptz("received_us") +
                 ", hz, v, slope, northing, easting, height, covariance, velocity,"
                 " smoothed_northing, smoothed_easting, smoothed_height, quality,"
                 " ST_SetSRID(ST_MakePoint(easting, northing, height), " +
                 std::to_string(srid) +
                 ") FROM fixes_staging"
                 " ON CONFLICT (station, seq) DO NOTHING");
  c_.prepare("gyrorts_insert_event",
             "INSERT INTO events (station, t, kind, from_state, state, reason, role) VALUES ($1, " +
                 micros_to_timestamptz("$2::bigint") +
                 ", $3, $4, $5, $6, $7) ON CONFLICT DO NOTHING");
  c_.prepare("gyrorts_insert_setup",
             "INSERT INTO setups (station, id, t, northing, easting, height, omega, convergence,"
             " gyro_constant, covariance, method, residuals, sigma0, quality) VALUES ($1, $2, " +
                 micros_to_timestamptz("$3::bigint") +
                 ", $4, $5, $6, $7, $8, $9, $10::float8[], $11, $12::jsonb, $13, $14)"
                 " ON CONFLICT (station, id) DO NOTHING");
}

batch_result db_sink::write(std::span<const service::fix> fixes,
                            std::span<const service::station_event> events,
                            std::span<const service::setup_record> setups) {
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
    const pqxx::result r = tx.exec_prepared(
        "gyrorts_insert_setup", valid_utf8(s.station), s.id, to_micros(s.t),
        format_double(s.northing), format_double(s.easting), format_double(s.height),
        format_double(s.omega), format_double(s.convergence), format_double(s.gyro_constant),
        format_double_array(s.covariance), valid_utf8(s.method), residuals, format_double(s.sigma0),
        valid_utf8(s.quality));
    out.setups_inserted += static_cast<std::uint64_t>(r.affected_rows());
  }
  tx.commit();
  return out;
}

}  // namespace gyrorts::service::store

// site.cpp: upserts and reads of the site tables.
#include "service/store/site.hpp"

#include "service/store/db_sink.hpp"
#include "service/store/pg_util.hpp"

#include <set>

namespace gyrorts::service::store {

namespace {

using f = std::string;  // every double goes as its exact text
f d(double v) {
  return format_double(v);
}

// Deletes the rows of `site` in `table` whose id is not in `keep`.
template <class Rows>
void prune(pqxx::work& tx, const std::string& table, const std::string& site, const Rows& keep) {
  std::set<std::string> ids;
  for (const auto& r : keep) ids.insert(r.id);
  for (const auto& row : tx.exec_params("SELECT id FROM " + table + " WHERE site = $1", site)) {
    const auto id = row[0].as<std::string>();
    if (!ids.contains(id))
      tx.exec_params("DELETE FROM " + table + " WHERE site = $1 AND id = $2", site, id);
  }
}

void upsert_control_points(pqxx::work& tx, const std::string& site,
                           const std::vector<control_point_row>& rows) {
  for (const auto& r : rows)
    tx.exec_params(
        "INSERT INTO control_points (site, id, name, northing, easting, height, sigma_northing,"
        " sigma_easting, sigma_height, prism_constant, reflector_height)"
        " VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11) ON CONFLICT (site, id) DO UPDATE"
        " SET name = excluded.name, northing = excluded.northing, easting = excluded.easting,"
        " height = excluded.height, sigma_northing = excluded.sigma_northing,"
        " sigma_easting = excluded.sigma_easting, sigma_height = excluded.sigma_height,"
        " prism_constant = excluded.prism_constant,"
        " reflector_height = excluded.reflector_height, updated_at = now()",
        site, valid_utf8(r.id), valid_utf8(r.name), d(r.northing), d(r.easting), d(r.height),
        d(r.sigma_northing), d(r.sigma_easting), d(r.sigma_height), d(r.prism_constant),
        d(r.reflector_height));
}

void upsert_targets(pqxx::work& tx, const std::string& site, const std::vector<target_row>& rows) {
  for (const auto& r : rows)
    tx.exec_params(
        "INSERT INTO targets (site, id, name, prism_constant, reflector_height, search_window,"
        " region) VALUES ($1, $2, $3, $4, $5, $6::jsonb, $7::jsonb) ON CONFLICT (site, id) DO"
        " UPDATE SET name = excluded.name, prism_constant = excluded.prism_constant,"
        " reflector_height = excluded.reflector_height,"
        " search_window = excluded.search_window, region = excluded.region, updated_at = now()",
        site, valid_utf8(r.id), valid_utf8(r.name), d(r.prism_constant), d(r.reflector_height),
        valid_utf8(r.search_window_json), valid_utf8(r.region_json));
}

}  // namespace

void replace_control_point_rows(pqxx::work& tx, const std::string& site,
                                const std::vector<control_point_row>& rows) {
  upsert_control_points(tx, site, rows);
  prune(tx, "control_points", site, rows);
}

void replace_target_rows(pqxx::work& tx, const std::string& site,
                         const std::vector<target_row>& rows) {
  upsert_targets(tx, site, rows);
  prune(tx, "targets", site, rows);
}

void save_site(pqxx::work& tx, const site_rows& site, bool replace) {
  const std::string sid = valid_utf8(site.site.id);
  tx.exec_params(
      "INSERT INTO sites (id, crs, lat_deg, lon_deg, mean_height, geoid_separation)"
      " VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT (id) DO UPDATE SET crs = excluded.crs,"
      " lat_deg = excluded.lat_deg, lon_deg = excluded.lon_deg,"
      " mean_height = excluded.mean_height, geoid_separation = excluded.geoid_separation,"
      " updated_at = now()",
      sid, valid_utf8(site.site.crs), d(site.site.lat_deg), d(site.site.lon_deg),
      d(site.site.mean_height), d(site.site.geoid_separation));
  for (const auto& r : site.instruments)
    tx.exec_params(
        "INSERT INTO instruments (site, id, model, serial_number, transport, address,"
        " angle_sigma_arcsec, distance_sigma_mm, distance_sigma_ppm, latency_ms)"
        " VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10) ON CONFLICT (site, id) DO UPDATE SET"
        " model = excluded.model, serial_number = excluded.serial_number,"
        " transport = excluded.transport, address = excluded.address,"
        " angle_sigma_arcsec = excluded.angle_sigma_arcsec,"
        " distance_sigma_mm = excluded.distance_sigma_mm,"
        " distance_sigma_ppm = excluded.distance_sigma_ppm, latency_ms = excluded.latency_ms,"
        " updated_at = now()",
        sid, valid_utf8(r.id), valid_utf8(r.model), valid_utf8(r.serial_number),
        valid_utf8(r.transport), valid_utf8(r.address), d(r.angle_sigma_arcsec),
        d(r.distance_sigma_mm), d(r.distance_sigma_ppm), d(r.latency_ms));
  for (const auto& r : site.stations)
    tx.exec_params(
        "INSERT INTO stations (site, id, name, instrument, approx_northing, approx_easting,"
        " approx_height, instrument_height) VALUES ($1, $2, $3, $4, $5, $6, $7, $8)"
        " ON CONFLICT (site, id) DO UPDATE SET name = excluded.name,"
        " instrument = excluded.instrument, approx_northing = excluded.approx_northing,"
        " approx_easting = excluded.approx_easting, approx_height = excluded.approx_height,"
        " instrument_height = excluded.instrument_height, updated_at = now()",
        sid, valid_utf8(r.id), valid_utf8(r.name), valid_utf8(r.instrument), d(r.approx_northing),
        d(r.approx_easting), d(r.approx_height), d(r.instrument_height));
  upsert_control_points(tx, sid, site.control_points);
  upsert_targets(tx, sid, site.targets);
  if (replace) {
    prune(tx, "instruments", sid, site.instruments);
    prune(tx, "stations", sid, site.stations);
    prune(tx, "control_points", sid, site.control_points);
    prune(tx, "targets", sid, site.targets);
  }
}

void save_site(const std::string& db_url, const site_rows& site, bool replace) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::work tx(*c);
  save_site(tx, site, replace);
  tx.commit();
}

site_rows load_site(const std::string& db_url, const std::string& site) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::read_transaction tx(*c);
  site_rows s;
  s.site.id = site;
  for (const auto& r : tx.exec_params(
           "SELECT crs, lat_deg, lon_deg, mean_height, geoid_separation FROM sites WHERE id = $1",
           site))
    s.site = {site,
              r[0].as<f>(),
              parse_double(r[1].c_str()),
              parse_double(r[2].c_str()),
              parse_double(r[3].c_str()),
              parse_double(r[4].c_str())};
  for (const auto& r : tx.exec_params(
           "SELECT id, model, serial_number, transport, address, angle_sigma_arcsec,"
           " distance_sigma_mm, distance_sigma_ppm, latency_ms FROM instruments WHERE site = $1"
           " ORDER BY id",
           site))
    s.instruments.push_back({r[0].as<f>(), r[1].as<f>(), r[2].as<f>(), r[3].as<f>(), r[4].as<f>(),
                             parse_double(r[5].c_str()), parse_double(r[6].c_str()),
                             parse_double(r[7].c_str()), parse_double(r[8].c_str())});
  for (const auto& r :
       tx.exec_params("SELECT id, name, instrument, approx_northing, approx_easting, approx_height,"
                      " instrument_height FROM stations WHERE site = $1 ORDER BY id",
                      site))
    s.stations.push_back({r[0].as<f>(), r[1].as<f>(), r[2].as<f>(), parse_double(r[3].c_str()),
                          parse_double(r[4].c_str()), parse_double(r[5].c_str()),
                          parse_double(r[6].c_str())});
  for (const auto& r : tx.exec_params(
           "SELECT id, name, northing, easting, height, sigma_northing, sigma_easting,"
           " sigma_height, prism_constant, reflector_height FROM control_points WHERE site = $1"
           " ORDER BY id",
           site))
    s.control_points.push_back(
        {r[0].as<f>(), r[1].as<f>(), parse_double(r[2].c_str()), parse_double(r[3].c_str()),
         parse_double(r[4].c_str()), parse_double(r[5].c_str()), parse_double(r[6].c_str()),
         parse_double(r[7].c_str()), parse_double(r[8].c_str()), parse_double(r[9].c_str())});
  for (const auto& r :
       tx.exec_params("SELECT id, name, prism_constant, reflector_height, search_window::text,"
                      " region::text FROM targets WHERE site = $1 ORDER BY id",
                      site))
    s.targets.push_back({r[0].as<f>(), r[1].as<f>(), parse_double(r[2].c_str()),
                         parse_double(r[3].c_str()), r[4].as<f>(), r[5].as<f>()});
  tx.commit();
  return s;
}

std::int64_t insert_gyro_calibration(const std::string& db_url, const gyro_calibration_row& row) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::work tx(*c);
  const auto r = tx.exec_params1(
      "INSERT INTO gyro_calibrations (instrument, calibrated_at, gyro_constant, sigma, runs,"
      " baseline, notes) VALUES ($1, " +
          micros_to_timestamptz("$2::bigint") + ", $3, $4, $5, $6::jsonb, $7) RETURNING id",
      valid_utf8(row.instrument), to_micros(row.calibrated_at), d(row.gyro_constant), d(row.sigma),
      row.runs, valid_utf8(row.baseline_json), valid_utf8(row.notes));
  tx.commit();
  return r[0].as<std::int64_t>();
}

std::vector<gyro_calibration_row> gyro_calibrations(const std::string& db_url,
                                                    const std::string& instrument) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::read_transaction tx(*c);
  std::vector<gyro_calibration_row> out;
  for (const auto& r : tx.exec_params(
           "SELECT id, instrument, " + timestamptz_to_micros("calibrated_at") +
               ", gyro_constant, sigma, runs, baseline::text, notes FROM gyro_calibrations"
               " WHERE instrument = $1 ORDER BY calibrated_at, id",
           instrument))
    out.push_back({r[0].as<std::int64_t>(), r[1].as<f>(), from_micros(r[2].as<std::int64_t>()),
                   parse_double(r[3].c_str()), parse_double(r[4].c_str()), r[5].as<int>(),
                   r[6].as<f>(), r[7].as<f>()});
  tx.commit();
  return out;
}

}  // namespace gyrorts::service::store

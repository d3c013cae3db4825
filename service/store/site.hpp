// site.hpp: the configured things of a site as rows (instruments, stations, control points,
// targets, gyro calibrations), written from the config at start and by the API.
#pragma once

#include <pqxx/pqxx>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrorts::service::store {

struct instrument_row {
  std::string id;
  std::string model;
  std::string serial_number;
  std::string transport;  // tcp or serial
  std::string address;    // host:port or the serial device
  double angle_sigma_arcsec = 0.0;
  double distance_sigma_mm = 0.0;
  double distance_sigma_ppm = 0.0;
  double latency_ms = 0.0;
};

struct station_row {
  std::string id;
  std::string name;
  std::string instrument;  // instrument_row::id
  double approx_northing = 0.0, approx_easting = 0.0, approx_height = 0.0;
  double instrument_height = 0.0;
};

struct control_point_row {
  std::string id;
  std::string name;
  double northing = 0.0, easting = 0.0, height = 0.0;
  double sigma_northing = 0.0, sigma_easting = 0.0, sigma_height = 0.0;
  double prism_constant = 0.0, reflector_height = 0.0;
};

struct target_row {
  std::string id;
  std::string name;
  double prism_constant = 0.0, reflector_height = 0.0;
  std::string search_window_json = "{}";  // JSON object text
  std::string region_json = "{}";         // JSON object text
};

struct gyro_calibration_row {
  std::int64_t id = 0;  // assigned by the database
  std::string instrument;
  std::chrono::system_clock::time_point calibrated_at;
  double gyro_constant = 0.0;  // rad
  double sigma = 0.0;          // rad
  int runs = 1;
  std::string baseline_json = "{}";
  std::string notes;
};

struct site_row {
  std::string id = "site";
  std::string crs;
  double lat_deg = 0.0, lon_deg = 0.0, mean_height = 0.0, geoid_separation = 0.0;
};

struct site_rows {
  site_row site;  // its id keys every row of the four tables below
  std::vector<instrument_row> instruments;
  std::vector<station_row> stations;
  std::vector<control_point_row> control_points;
  std::vector<target_row> targets;
};

// Upserts the site and every row in one transaction. With `replace`, rows of that site in those
// four tables that are not in `site` are deleted (the lists are the whole truth); other sites'
// rows stay. Throws db_unavailable or pqxx errors.
void save_site(const std::string& db_url, const site_rows& site, bool replace);
// The same inside the caller's transaction.
void save_site(pqxx::work& tx, const site_rows& site, bool replace);
// Replaces the site's control_points / targets rows by `rows` (inside the caller's transaction).
void replace_control_point_rows(pqxx::work& tx, const std::string& site,
                                const std::vector<control_point_row>& rows);
void replace_target_rows(pqxx::work& tx, const std::string& site,
                         const std::vector<target_row>& rows);
// The rows of one site (its id; the site row's other fields as stored, defaults when none is).
site_rows load_site(const std::string& db_url, const std::string& site = "site");

// Stores a calibration and returns its id; lists an instrument's calibrations, oldest first.
std::int64_t insert_gyro_calibration(const std::string& db_url, const gyro_calibration_row& row);
std::vector<gyro_calibration_row> gyro_calibrations(const std::string& db_url,
                                                    const std::string& instrument);

}  // namespace gyrorts::service::store

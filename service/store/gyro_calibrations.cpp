// gyro_calibrations.cpp: the gyro_calibrations table's rows of a station's calibrations.
#include "service/store/gyro_calibrations.hpp"

#include "service/store/db_sink.hpp"
#include "service/store/pg_util.hpp"

namespace gyrorts::service::store {

namespace {

using records::gyro_calibration_record;

const std::string columns = "id, site, station, serial_number, instrument_name, " +
                            timestamptz_to_micros("calibrated_at") +
                            ", operator, location::text, run_values::text, accepted, " +
                            timestamptz_to_micros("accepted_at") + ", coalesce(accepted_by, '')";

// The runs as stored: the raw values in radians (the record is computed again from them when
// read, so the stored figures and the served ones never disagree) beside the served ones.
nlohmann::json stored_runs(const records::calibration_result& result) {
  auto out = records::runs_json(result);
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    out[i]["hz_rad"] = result.runs[i].seek.hz;
    out[i]["gyro_azimuth_rad"] = result.runs[i].seek.gyro_azimuth;
    out[i]["sigma_rad"] = result.runs[i].seek.sigma;
  }
  return out;
}

nlohmann::json stored_location(const gyro_calibration_record& r) {
  return {{"northing", r.northing},
          {"easting", r.easting},
          {"height", r.height},
          {"setup", r.setup},
          {"omega_rad", r.at.omega},
          {"sigma_omega_rad", r.at.sigma_omega},
          {"convergence_rad", r.at.convergence},
          {"fallback_sigma_rad", r.at.fallback_sigma}};
}

gyro_calibration_record record_of(const pqxx::row& row) {
  gyro_calibration_record r;
  r.id = row[0].as<std::int64_t>();
  r.site = row[1].as<std::string>();
  r.station = row[2].as<std::string>();
  r.serial = row[3].as<std::string>();
  r.instrument_name = row[4].as<std::string>();
  r.t = from_micros(row[5].as<std::int64_t>());
  r.by = row[6].as<std::string>();
  const auto location = nlohmann::json::parse(row[7].c_str(), nullptr, false);
  if (location.is_object()) {
    r.northing = location.value("northing", 0.0);
    r.easting = location.value("easting", 0.0);
    r.height = location.value("height", 0.0);
    r.setup = location.value("setup", std::int64_t{0});
    r.at.omega = location.value("omega_rad", 0.0);
    r.at.sigma_omega = location.value("sigma_omega_rad", 0.0);
    r.at.convergence = location.value("convergence_rad", 0.0);
    r.at.fallback_sigma = location.value("fallback_sigma_rad", 0.0);
  }
  std::vector<records::north_seek_run> runs;
  const auto stored = nlohmann::json::parse(row[8].c_str(), nullptr, false);
  if (stored.is_array())
    for (const auto& s : stored) {
      if (!s.is_object()) continue;
      records::north_seek_run run;
      run.hz = s.value("hz_rad", 0.0);
      run.gyro_azimuth = s.value("gyro_azimuth_rad", 0.0);
      run.sigma = s.value("sigma_rad", 0.0);
      runs.push_back(run);
    }
  if (runs.size() >= 2) r.result = records::calibrate_gyro(r.at, runs);
  r.accepted = row[9].as<bool>();
  if (!row[10].is_null()) r.accepted_at = from_micros(row[10].as<std::int64_t>());
  r.accepted_by = row[11].as<std::string>();
  return r;
}

template <class... Args>
std::vector<gyro_calibration_record> select(const std::string& db_url, const std::string& where,
                                            Args&&... args) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::read_transaction tx(*c);
  std::vector<gyro_calibration_record> out;
  for (const auto& row : tx.exec_params("SELECT " + columns + " FROM gyro_calibrations " + where,
                                        std::forward<Args>(args)...))
    out.push_back(record_of(row));
  tx.commit();
  return out;
}

// Rows written by this service: a station's calibrations (older rows of a surface baseline have
// no station).
const std::string own = "station <> '' AND ";

}  // namespace

gyro_calibration_record store_gyro_calibration(const std::string& db_url,
                                               const gyro_calibration_record& record) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::work tx(*c);
  const auto row = tx.exec_params1(
      "INSERT INTO gyro_calibrations (instrument, calibrated_at, gyro_constant, sigma, runs,"
      " site, station, serial_number, instrument_name, operator, location, run_values,"
      " sigma_single, sigma_orientation, outlier_test) VALUES ($1, " +
          micros_to_timestamptz("$2::bigint") +
          ", $3, $4, $5, $6, $7, $8, $9, $10, $11::jsonb, $12::jsonb, $13, $14, $15::jsonb)"
          " RETURNING id",
      valid_utf8(record.station), to_micros(record.t), format_double(record.result.gyro_constant),
      format_double(record.result.sigma_mean), static_cast<int>(record.result.runs.size()),
      valid_utf8(record.site), valid_utf8(record.station), valid_utf8(record.serial),
      valid_utf8(record.instrument_name), valid_utf8(record.by), stored_location(record).dump(),
      stored_runs(record.result).dump(), format_double(record.result.sigma_single),
      format_double(record.result.sigma_orientation),
      records::outlier_test_json(record.result).dump());
  tx.commit();
  auto out = record;
  out.id = row[0].as<std::int64_t>();
  out.t = from_micros(to_micros(record.t));
  return out;
}

std::vector<gyro_calibration_record> gyro_calibrations(const std::string& db_url,
                                                       const gyro_calibration_filter& filter) {
  return select(db_url,
                "WHERE " + own +
                    "site = $1 AND ($2 = '' OR station = $2) AND ($3 = '' OR"
                    " serial_number = $3) ORDER BY calibrated_at, id",
                filter.site, filter.station.value_or(""), filter.serial.value_or(""));
}

std::vector<gyro_calibration_record> all_gyro_calibrations(
    const std::string& db_url, const std::optional<std::string>& serial) {
  return select(db_url,
                "WHERE " + own + "($1 = '' OR serial_number = $1) ORDER BY site, calibrated_at, id",
                serial.value_or(""));
}

std::optional<gyro_calibration_record> gyro_calibration(const std::string& db_url,
                                                        const std::string& site, std::int64_t id) {
  auto rows = select(db_url, "WHERE " + own + "site = $1 AND id = $2", site, id);
  if (rows.empty()) return std::nullopt;
  return rows.front();
}

std::optional<gyro_calibration_record> accept_gyro_calibration(const std::string& db_url,
                                                               const std::string& site,
                                                               std::int64_t id,
                                                               const std::string& by) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::work tx(*c);
  const auto rows = tx.exec_params(
      "UPDATE gyro_calibrations SET accepted = true, accepted_at ="
      " now(), accepted_by = $3 WHERE " +
          own + "site = $1 AND id = $2 AND NOT accepted RETURNING " + columns,
      site, id, valid_utf8(by));
  tx.commit();
  if (rows.empty()) return std::nullopt;
  return record_of(rows[0]);
}

std::vector<gyro_calibration_record> accepted_gyro_constants(const std::string& db_url,
                                                             const std::string& site) {
  return select(db_url,
                "WHERE id IN (SELECT DISTINCT ON (serial_number) id FROM gyro_calibrations"
                " WHERE " +
                    own +
                    "site = $1 AND accepted ORDER BY serial_number, accepted_at DESC, id DESC)"
                    " ORDER BY serial_number",
                site);
}

}  // namespace gyrorts::service::store

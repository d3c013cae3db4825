// gyro_calibrations.hpp: storing, listing and accepting the gyro calibrations a station
// determined (table gyro_calibrations, migration 0007).
#pragma once

#include "service/records/gyro_calibration.hpp"

#include <optional>
#include <string>
#include <vector>

namespace gyrorts::service::store {

// Stores a finished calibration (not accepted) in one transaction; returns it with its id.
// Throws db_unavailable or pqxx errors; nothing is stored then.
records::gyro_calibration_record store_gyro_calibration(
    const std::string& db_url, const records::gyro_calibration_record& record);

// A site's calibrations, oldest first: of one station, of one instrument (serial), or all (an
// empty station or serial is no filter).
struct gyro_calibration_filter {
  std::string site;
  std::optional<std::string> station;
  std::optional<std::string> serial;
};
std::vector<records::gyro_calibration_record> gyro_calibrations(
    const std::string& db_url, const gyro_calibration_filter& filter);
// Every site's, for `gyrorts gyro-calibrations` (site empty: all sites).
std::vector<records::gyro_calibration_record> all_gyro_calibrations(
    const std::string& db_url, const std::optional<std::string>& serial);

// One calibration of a site by id, if there is one.
std::optional<records::gyro_calibration_record> gyro_calibration(const std::string& db_url,
                                                                 const std::string& site,
                                                                 std::int64_t id);

// Marks it accepted by `by` now, unless it is accepted already (then nothing: returns nothing).
std::optional<records::gyro_calibration_record> accept_gyro_calibration(const std::string& db_url,
                                                                        const std::string& site,
                                                                        std::int64_t id,
                                                                        const std::string& by);

// The latest accepted calibration (by acceptance time) of each serial number of a site.
std::vector<records::gyro_calibration_record> accepted_gyro_constants(const std::string& db_url,
                                                                      const std::string& site);

}  // namespace gyrorts::service::store

// gyro_calibration.hpp: the gyro constant from north seeks on a station oriented from control
// points (docs/method.md, "Calibrating the gyro constant on a station"): per run
// Delta_i = (hz_i + omega) + gamma - alpha_gyro_i, the mean, its sigma, each run's residual and
// Baarda's w-test on the normalised residuals; and the stored record of one calibration.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace gyrorts::service::records {

// The runs a calibration may ask for (the API refuses others).
inline constexpr int min_calibration_runs = 2;
inline constexpr int max_calibration_runs = 50;
// Baarda's w-test: a run is suspect when |w| exceeds the standard normal's two-sided quantile for
// alpha = 0.001.
inline constexpr double outlier_critical_w = 3.29;

// One north seek: the circle reading the telescope stopped at and the gyro's result there.
struct north_seek_run {
  double hz = 0.0;            // rad
  double gyro_azimuth = 0.0;  // rad
  double sigma = 0.0;         // the gyro's own sigma of the run, rad (0: none reported)
};

// What the station knows without the gyro.
struct calibration_station {
  double omega = 0.0;           // grid azimuth of the circle's zero, from the control points, rad
  double sigma_omega = 0.0;     // its sigma, rad (common to every run)
  double convergence = 0.0;     // meridian convergence at the station, rad
  double fallback_sigma = 0.0;  // a run's a-priori sigma when the gyro reports none, rad
};

struct calibration_run {
  north_seek_run seek;
  double delta = 0.0;     // this run's gyro constant, rad, in [-pi, pi)
  double residual = 0.0;  // delta - mean, rad
  double w = 0.0;         // residual / (sigma0 * sqrt(1 - 1/n))
};

struct calibration_result {
  double gyro_constant = 0.0;      // the mean Delta, rad, in [-pi, pi)
  double sigma_mean = 0.0;         // sigma of the mean from the runs' scatter: s / sqrt(n), rad
  double sigma_single = 0.0;       // s = sqrt(sum r^2 / (n - 1)), rad
  double sigma_apriori = 0.0;      // sigma0 of one run the w-test uses, rad
  double sigma_orientation = 0.0;  // omega's sigma, rad
  double sigma_total = 0.0;        // sqrt(sigma_mean^2 + sigma_orientation^2), rad
  std::vector<calibration_run> runs;
  // The run with the largest |w| when that exceeds outlier_critical_w (0-based), else nothing.
  std::optional<std::size_t> suspect;
  bool passed() const { return !suspect; }
};

// Delta = (hz + omega) + gamma - alpha_gyro, in [-pi, pi) (docs/method.md).
double delta_of_run(const north_seek_run& run, double omega, double convergence);

// The mean (the differences taken the short way round +-pi), sigmas, residuals and the w-test;
// sigma0 is the root mean square of the sigmas the gyro reported, or fallback_sigma when any run
// reported none. Throws std::invalid_argument for fewer than two runs.
calibration_result calibrate_gyro(const calibration_station& station,
                                  std::span<const north_seek_run> runs);

// A calibration as stored (table gyro_calibrations) and served.
struct gyro_calibration_record {
  std::int64_t id = 0;  // assigned by the store
  std::string site;
  std::string station;
  std::string serial;  // the instrument's serial number (from its identity at connect)
  std::string instrument_name;
  std::chrono::system_clock::time_point t;  // when the last run ended
  std::string by;                           // the operator (the token's name)
  // Where: the station's position and orientation from the control points.
  double northing = 0.0, easting = 0.0, height = 0.0;
  std::int64_t setup = 0;  // the set-up the station stood on
  calibration_station at;
  calibration_result result;
  bool accepted = false;
  std::optional<std::chrono::system_clock::time_point> accepted_at;
  std::string accepted_by;
};

// The constant of an accepted calibration, as the stations use it.
struct accepted_gyro_constant {
  std::int64_t calibration = 0;  // its id
  double constant = 0.0;         // rad
};

// Why the calibration cannot become the instrument's constant (already accepted, a run failing
// the w-test), or nothing when it can.
std::optional<std::string> acceptance_refusal(const gyro_calibration_record& record);

// Arcseconds and degrees, as the API, the CLI and the store's jsonb serve them.
nlohmann::json runs_json(const calibration_result& result);
nlohmann::json outlier_test_json(const calibration_result& result);
nlohmann::json to_json(const gyro_calibration_record& record);

}  // namespace gyrorts::service::records

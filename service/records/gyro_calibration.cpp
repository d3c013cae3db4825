// gyro_calibration.cpp: the gyro constant from north seeks on a station oriented from control
// points, Baarda's w-test, and the record as JSON.
#include "service/records/gyro_calibration.hpp"

#include "geo/angles.hpp"
#include "service/hub/fix_json.hpp"

#include <cmath>
#include <stdexcept>

namespace gyrorts::service::records {

double delta_of_run(const north_seek_run& run, double omega, double convergence) {
  return geo::normalize_pi(run.hz + omega + convergence - run.gyro_azimuth);
}

calibration_result calibrate_gyro(const calibration_station& station,
                                  std::span<const north_seek_run> runs) {
  if (runs.size() < 2) throw std::invalid_argument("a gyro calibration needs two runs or more");
  calibration_result out;
  out.sigma_orientation = station.sigma_omega;
  const double n = static_cast<double>(runs.size());
  // Differences from the first run, so that values either side of +-pi stay together.
  const double reference = delta_of_run(runs.front(), station.omega, station.convergence);
  double sum = 0.0;
  bool every_sigma = true;
  double sigma_squares = 0.0;
  for (const auto& seek : runs) {
    calibration_run r;
    r.seek = seek;
    r.delta = delta_of_run(seek, station.omega, station.convergence);
    sum += geo::angle_difference(r.delta, reference);
    every_sigma = every_sigma && seek.sigma > 0.0;
    sigma_squares += seek.sigma * seek.sigma;
    out.runs.push_back(r);
  }
  const double mean_offset = sum / n;
  out.gyro_constant = geo::normalize_pi(reference + mean_offset);
  double squares = 0.0;
  for (auto& r : out.runs) {
    r.residual = geo::angle_difference(r.delta, reference) - mean_offset;
    squares += r.residual * r.residual;
  }
  out.sigma_single = std::sqrt(squares / (n - 1.0));
  out.sigma_mean = out.sigma_single / std::sqrt(n);
  out.sigma_total = std::hypot(out.sigma_mean, out.sigma_orientation);
  out.sigma_apriori = every_sigma ? std::sqrt(sigma_squares / n) : station.fallback_sigma;
  // The residual of an equally weighted mean has sigma0 * sqrt(1 - 1/n).
  const double sigma_residual = out.sigma_apriori * std::sqrt(1.0 - 1.0 / n);
  double worst = 0.0;
  for (std::size_t i = 0; i < out.runs.size(); ++i) {
    auto& r = out.runs[i];
    r.w = sigma_residual > 0.0 ? r.residual / sigma_residual : 0.0;
    if (std::abs(r.w) > outlier_critical_w && std::abs(r.w) > worst) {
      worst = std::abs(r.w);
      out.suspect = i;
    }
  }
  return out;
}

std::optional<std::string> acceptance_refusal(const gyro_calibration_record& record) {
  if (record.accepted)
    return "gyro calibration " + std::to_string(record.id) + " is already accepted";
  if (const auto s = record.result.suspect) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "run %zu fails the outlier test (|w| %.2f > %.2f): calibrate again", *s + 1,
                  std::abs(record.result.runs[*s].w), outlier_critical_w);
    return "gyro calibration " + std::to_string(record.id) + ": " + text;
  }
  return std::nullopt;
}

nlohmann::json runs_json(const calibration_result& result) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const auto& r = result.runs[i];
    out.push_back({{"run", i + 1},
                   {"hz_deg", geo::rad_to_deg(r.seek.hz)},
                   {"gyro_azimuth_deg", geo::rad_to_deg(r.seek.gyro_azimuth)},
                   {"reported_sigma_arcsec", geo::rad_to_arcsec(r.seek.sigma)},
                   {"delta_arcsec", geo::rad_to_arcsec(r.delta)},
                   {"residual_arcsec", geo::rad_to_arcsec(r.residual)},
                   {"w", r.w},
                   {"suspect", result.suspect == i}});
  }
  return out;
}

nlohmann::json outlier_test_json(const calibration_result& result) {
  return {{"test", "baarda_w"},
          {"alpha", 0.001},
          {"critical_w", outlier_critical_w},
          {"sigma0_arcsec", geo::rad_to_arcsec(result.sigma_apriori)},
          {"passed", result.passed()},
          {"suspect_run", result.suspect ? nlohmann::json(*result.suspect + 1) : nlohmann::json()}};
}

nlohmann::json to_json(const gyro_calibration_record& record) {
  const auto& r = record.result;
  return {
      {"id", record.id},
      {"station", record.station},
      {"instrument", {{"serial", record.serial}, {"name", record.instrument_name}}},
      {"t", format_utc(record.t)},
      {"by", record.by},
      {"location",
       {{"northing", record.northing},
        {"easting", record.easting},
        {"height", record.height},
        {"setup", record.setup},
        {"omega_deg", geo::rad_to_deg(record.at.omega)},
        {"sigma_omega_arcsec", geo::rad_to_arcsec(record.at.sigma_omega)},
        {"convergence_arcsec", geo::rad_to_arcsec(record.at.convergence)}}},
      {"runs", r.runs.size()},
      {"gyro_constant_arcsec", geo::rad_to_arcsec(r.gyro_constant)},
      {"sigma_mean_arcsec", geo::rad_to_arcsec(r.sigma_mean)},
      {"sigma_single_arcsec", geo::rad_to_arcsec(r.sigma_single)},
      {"sigma_total_arcsec", geo::rad_to_arcsec(r.sigma_total)},
      {"run_values", runs_json(r)},
      {"outlier_test", outlier_test_json(r)},
      {"accepted", record.accepted},
      {"accepted_at",
       record.accepted_at ? nlohmann::json(format_utc(*record.accepted_at)) : nlohmann::json()},
      {"accepted_by", record.accepted ? nlohmann::json(record.accepted_by) : nlohmann::json()},
  };
}

}  // namespace gyrorts::service::records

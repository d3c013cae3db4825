// fix_json.cpp: JSON forms of fixes, events and set-ups; ISO 8601 UTC formatting and parsing.
#include "service/hub/fix_json.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace gyrorts::service {
namespace {

using std::chrono::duration_cast;
using std::chrono::microseconds;

constexpr double arcsec_per_rad = 180.0 / std::numbers::pi * 3600.0;

double sigma_of(double variance) {
  return variance > 0.0 ? std::sqrt(variance) : 0.0;
}

// Parses exactly `width` digits at text[pos]; advances pos.
std::optional<int> digits(std::string_view text, std::size_t& pos, std::size_t width) {
  if (pos + width > text.size()) return std::nullopt;
  int value = 0;
  for (std::size_t i = 0; i < width; ++i) {
    const char c = text[pos + i];
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  pos += width;
  return value;
}

bool expect(std::string_view text, std::size_t& pos, char c) {
  if (pos >= text.size() || text[pos] != c) return false;
  ++pos;
  return true;
}

}  // namespace

std::string format_utc(clock::time_point t) {
  const auto us = duration_cast<microseconds>(t.time_since_epoch());
  auto day = std::chrono::floor<std::chrono::days>(us);
  auto rest = us - day;
  const std::chrono::year_month_day ymd{std::chrono::sys_days{day}};
  const std::chrono::hh_mm_ss<microseconds> hms{rest};
  std::array<char, 40> buf{};
  const int n = std::snprintf(
      buf.data(), buf.size(), "%04d-%02u-%02uT%02d:%02d:%02d.%06lldZ", static_cast<int>(ymd.year()),
      static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()),
      static_cast<int>(hms.hours().count()), static_cast<int>(hms.minutes().count()),
      static_cast<int>(hms.seconds().count()), static_cast<long long>(hms.subseconds().count()));
  return std::string(buf.data(), n > 0 ? static_cast<std::size_t>(n) : 0);
}

std::optional<clock::time_point> parse_utc(std::string_view text) {
  std::size_t pos = 0;
  const auto y = digits(text, pos, 4);
  if (!y || !expect(text, pos, '-')) return std::nullopt;
  const auto mo = digits(text, pos, 2);
  if (!mo || !expect(text, pos, '-')) return std::nullopt;
  const auto d = digits(text, pos, 2);
  if (!d || !expect(text, pos, 'T')) return std::nullopt;
  const auto h = digits(text, pos, 2);
  if (!h || !expect(text, pos, ':')) return std::nullopt;
  const auto mi = digits(text, pos, 2);
  if (!mi || !expect(text, pos, ':')) return std::nullopt;
  const auto s = digits(text, pos, 2);
  if (!s) return std::nullopt;
  long long frac_us = 0;
  if (pos < text.size() && text[pos] == '.') {
    ++pos;
    std::size_t n = 0;
    long long scale = 100000;
    while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
      if (n < 6) frac_us += (text[pos] - '0') * scale;
      scale /= 10;
      ++pos;
      ++n;
    }
    if (n == 0 || n > 9) return std::nullopt;
  }
  int offset_min = 0;
  if (pos < text.size() && text[pos] == 'Z') {
    ++pos;
  } else if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) {
    const int sign = text[pos] == '-' ? -1 : 1;
    ++pos;
    const auto oh = digits(text, pos, 2);
    if (!oh || !expect(text, pos, ':')) return std::nullopt;
    const auto om = digits(text, pos, 2);
    if (!om || *oh > 23 || *om > 59) return std::nullopt;
    offset_min = sign * (*oh * 60 + *om);
  } else {
    return std::nullopt;
  }
  if (pos != text.size()) return std::nullopt;
  if (*h > 23 || *mi > 59 || *s > 60) return std::nullopt;
  // system_clock counts nanoseconds in 64 bits: keep well inside its range (1678..2262).
  if (*y < 1900 || *y > 2200) return std::nullopt;
  const std::chrono::year_month_day ymd{std::chrono::year{*y},
                                        std::chrono::month{static_cast<unsigned>(*mo)},
                                        std::chrono::day{static_cast<unsigned>(*d)}};
  if (!ymd.ok()) return std::nullopt;
  const auto tp = std::chrono::sys_days{ymd} + std::chrono::hours{*h} + std::chrono::minutes{*mi} +
                  std::chrono::seconds{*s} + microseconds{frac_us} -
                  std::chrono::minutes{offset_min};
  return clock::time_point{duration_cast<clock::duration>(tp.time_since_epoch())};
}

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json quality_to_json(std::uint32_t quality) {
  nlohmann::json flags = nlohmann::json::array();
  if ((quality & quality_rc_warning) != 0) flags.push_back("rc_warning");
  if ((quality & quality_kalman_rejected) != 0) flags.push_back("kalman_rejected");
  if ((quality & quality_predicted) != 0) flags.push_back("predicted");
  if ((quality & quality_stale_setup) != 0) flags.push_back("stale_setup");
  return flags;
}

nlohmann::json fix_to_json(const fix& value) {
  return {
      {"type", "fix"},
      {"station", value.station},
      {"target", value.target},
      {"setup", value.setup_id},
      {"seq", value.seq},
      {"t", format_utc(value.measured_at)},
      {"northing", value.position.northing},
      {"easting", value.position.easting},
      {"height", value.position.height},
      {"latitude", number_or_null(value.geodetic.latitude)},
      {"longitude", number_or_null(value.geodetic.longitude)},
      {"ellipsoidal_height", number_or_null(value.geodetic.ellipsoidal_height)},
      // Metres, the geodetic ones too: along the meridian and the parallel they are the grid's
      // north and east sigmas (the scale factor is within 3e-4 of 1), the height's for the
      // ellipsoidal height (a constant geoid separation adds no error).
      {"sigma",
       {{"northing", sigma_of(value.covariance[0])},
        {"easting", sigma_of(value.covariance[4])},
        {"height", sigma_of(value.covariance[8])},
        {"latitude", sigma_of(value.covariance[0])},
        {"longitude", sigma_of(value.covariance[4])},
        {"ellipsoidal_height", sigma_of(value.covariance[8])}}},
      {"velocity",
       {{"northing", value.velocity[0]},
        {"easting", value.velocity[1]},
        {"height", value.velocity[2]}}},
      {"quality", quality_to_json(value.quality)},
  };
}

nlohmann::json event_to_json(const station_event& event) {
  return {{"type", "state"},
          {"station", event.station},
          {"state", event.state},
          {"reason", event.reason},
          {"t", format_utc(event.t)}};
}

nlohmann::json event_record_to_json(const station_event& event) {
  nlohmann::json j = event_to_json(event);
  switch (event.type) {
    case station_event::kind::state_change:
      j["kind"] = "state_change";
      break;
    case station_event::kind::command:
      j["kind"] = "command";
      break;
    case station_event::kind::fault:
      j["kind"] = "fault";
      break;
    case station_event::kind::alert:
      j["kind"] = "alert";
      break;
  }
  j["from"] = event.from_state;
  j["role"] = event.role;
  return j;
}

nlohmann::json setup_to_json(const setup_record& setup) {
  nlohmann::json residuals = nlohmann::json::array();
  if (!setup.residuals_json.empty()) {
    residuals = nlohmann::json::parse(setup.residuals_json, nullptr, false);
    if (residuals.is_discarded()) residuals = nlohmann::json::array();
  }
  auto face =
      nlohmann::json::parse(setup.face_json.empty() ? "{}" : setup.face_json, nullptr, false);
  if (face.is_discarded()) face = nlohmann::json::object();
  return {
      {"id", setup.id},
      {"station", setup.station},
      {"t", format_utc(setup.t)},
      {"northing", setup.northing},
      {"easting", setup.easting},
      {"height", setup.height},
      // Angles at the edge: the orientation in degrees, the small ones in arcseconds.
      {"omega_deg", setup.omega * 180.0 / std::numbers::pi},
      {"convergence_arcsec", setup.convergence * arcsec_per_rad},
      {"gyro_constant_arcsec", setup.gyro_constant * arcsec_per_rad},
      {"sigma",
       {{"northing", sigma_of(setup.covariance[0])},
        {"easting", sigma_of(setup.covariance[5])},
        {"height", sigma_of(setup.covariance[10])},
        {"omega_arcsec", sigma_of(setup.covariance[15]) * arcsec_per_rad}}},
      {"method", setup.method},
      {"residuals", std::move(residuals)},
      {"sigma0", setup.sigma0},
      {"quality", setup.quality},
      {"face", std::move(face)},
      // What it used: the control point list's stored version (null: not known) and the gyro
      // calibration (null: the configured gyro_constant_arcsec).
      {"control_points_version", setup.control_points_version > 0
                                     ? nlohmann::json(setup.control_points_version)
                                     : nlohmann::json(nullptr)},
      {"gyro_calibration", setup.gyro_calibration > 0 ? nlohmann::json(setup.gyro_calibration)
                                                      : nlohmann::json(nullptr)},
      {"gyro_constant_source", setup.gyro_calibration > 0 ? "calibration" : "config"},
  };
}

}  // namespace gyrorts::service

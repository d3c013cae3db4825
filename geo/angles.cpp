// angles.cpp: angle unit conversions and normalisation.
#include "geo/angles.hpp"

#include <cmath>
#include <cstdio>

namespace gyrorts::geo {

double dms_to_rad(const dms& value) {
  const double deg = value.degrees + value.minutes / 60.0 + value.seconds / 3600.0;
  return deg_to_rad(value.negative ? -deg : deg);
}

dms rad_to_dms(double rad) {
  dms out;
  out.negative = rad < 0.0;
  double total_seconds = std::abs(rad_to_deg(rad)) * 3600.0;
  const double whole_degrees = std::floor(total_seconds / 3600.0);
  total_seconds -= whole_degrees * 3600.0;
  const double whole_minutes = std::floor(total_seconds / 60.0);
  total_seconds -= whole_minutes * 60.0;
  out.degrees = static_cast<int>(whole_degrees);
  out.minutes = static_cast<int>(whole_minutes);
  out.seconds = total_seconds;
  return out;
}

std::string format_dms(double rad, int decimals) {
  // Round at the requested precision first so that 59.9996" never prints as 60.000".
  const double scale = std::pow(10.0, decimals);
  const double rounded_seconds = std::round(std::abs(rad_to_arcsec(rad)) * scale) / scale;
  dms parts = rad_to_dms(arcsec_to_rad(rounded_seconds));
  if (parts.seconds * scale >= 60.0 * scale - 0.5) {
    parts.seconds = 0.0;
    if (++parts.minutes == 60) {
      parts.minutes = 0;
      ++parts.degrees;
    }
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%s%d°%02d'%0*.*f\"", rad < 0.0 ? "-" : "", parts.degrees,
                parts.minutes, decimals > 0 ? decimals + 3 : 2, decimals, parts.seconds);
  return buffer;
}

double normalize_2pi(double rad) {
  double out = std::fmod(rad, two_pi);
  if (out < 0.0) out += two_pi;
  if (out >= two_pi) out = 0.0;  // fmod of a tiny negative number plus 2*pi can round up to 2*pi
  return out;
}

double normalize_pi(double rad) {
  double out = normalize_2pi(rad + pi) - pi;
  if (out >= pi) out -= two_pi;
  return out;
}

double angle_difference(double a, double b) {
  return normalize_pi(a - b);
}

}  // namespace gyrorts::geo

// angles.hpp: angle units (radians, degrees, DMS, gon, arcseconds) and normalisation.
#pragma once

#include <numbers>
#include <string>

namespace gyrorts::geo {

inline constexpr double pi = std::numbers::pi;
inline constexpr double two_pi = 2.0 * std::numbers::pi;
inline constexpr double arcsec_per_rad = 180.0 * 3600.0 / std::numbers::pi;

constexpr double deg_to_rad(double deg) {
  return deg * pi / 180.0;
}
constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / pi;
}
constexpr double gon_to_rad(double gon) {
  return gon * pi / 200.0;
}
constexpr double rad_to_gon(double rad) {
  return rad * 200.0 / pi;
}
constexpr double arcsec_to_rad(double arcsec) {
  return arcsec / arcsec_per_rad;
}
constexpr double rad_to_arcsec(double rad) {
  return rad * arcsec_per_rad;
}

// Degrees, minutes, seconds. The sign of the whole angle is carried by `negative`.
struct dms {
  bool negative = false;
  int degrees = 0;
  int minutes = 0;
  double seconds = 0.0;
};

double dms_to_rad(const dms& value);
dms rad_to_dms(double rad);
// Formats as D°MM'SS.sss" with `decimals` digits of seconds.
std::string format_dms(double rad, int decimals = 3);

// Normalises to [0, 2*pi).
double normalize_2pi(double rad);
// Normalises to [-pi, pi).
double normalize_pi(double rad);
// The signed difference a - b, taken the short way round: in [-pi, pi).
double angle_difference(double a, double b);

}  // namespace gyrorts::geo

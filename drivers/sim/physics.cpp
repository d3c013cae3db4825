// physics.cpp: site projection factors, the true sight through the inverse reductions, tilt.
#include "drivers/sim/physics.hpp"

#include "geo/angles.hpp"
#include "geo/orientation.hpp"

#include <cmath>

namespace gyrorts::sim {
namespace {

geo::crs make_crs(const site_params& site) {
  return geo::crs::of_site(site.crs, site.lat_deg, site.lon_deg);
}

}  // namespace

site_geodesy::site_geodesy(const site_params& site) : site_(site), crs_(make_crs(site)) {}

geo::projection_factors site_geodesy::factors_at(const geo::grid_point& position) const {
  if (cached_at_ && cached_at_->northing == position.northing &&
      cached_at_->easting == position.easting) {
    return cached_;
  }
  const auto latlon = crs_.inverse(position.northing, position.easting);
  cached_ = crs_.factors(latlon.lat_deg, latlon.lon_deg);
  cached_at_ = position;
  return cached_;
}

geo::reduction_params site_geodesy::reduction_at(const geo::grid_point& station) const {
  geo::reduction_params p;
  p.refraction_k = site_.refraction_k;
  p.earth_radius = site_.earth_radius;
  p.mean_height = site_.mean_height;
  p.grid_scale = factors_at(station).scale_factor;
  return p;
}

true_sight sight_between(const geo::grid_point& station_mark, double omega,
                         double instrument_height, const geo::grid_point& target_mark,
                         double reflector_height, const geo::reduction_params& params) {
  true_sight s;
  s.grid_azimuth = geo::grid_bearing(station_mark, target_mark);
  s.grid_distance = std::hypot(target_mark.northing - station_mark.northing,
                               target_mark.easting - station_mark.easting);
  const auto sz =
      geo::slope_and_zenith_from_grid(s.grid_distance, target_mark.height - station_mark.height,
                                      instrument_height, reflector_height, params);
  s.hz = geo::normalize_2pi(s.grid_azimuth - omega);
  s.v = sz.zenith;
  s.slope = sz.slope;
  return s;
}

incline incline_at(double tilt_x, double tilt_y, double hz) {
  const double c = std::cos(hz), s = std::sin(hz);
  return {-tilt_x * s + tilt_y * c, tilt_x * c + tilt_y * s};
}

reading_error tilt_error(const incline& tilt, double v) {
  const double sv = std::sin(v);
  const double cot = std::abs(sv) > 1e-9 ? std::cos(v) / sv : 0.0;
  return {tilt.cross * cot, tilt.length};
}

double quantize(double value, double resolution) {
  if (!(resolution > 0.0)) return value;
  return std::round(value / resolution) * resolution;
}

void to_face_two(double& hz, double& v) {
  hz = geo::normalize_2pi(hz + geo::pi);
  v = geo::two_pi - v;
}

}  // namespace gyrorts::sim

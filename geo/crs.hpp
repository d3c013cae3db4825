// crs.hpp: projected coordinate reference systems through PROJ (grid coordinates, scale,
// convergence).
#pragma once

#include "geo/types.hpp"

#include <memory>
#include <string>
#include <string_view>

namespace gyrorts::geo {

// Geodetic latitude and longitude on the CRS's own datum (CGCS2000 for the Chinese zones), degrees.
struct geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

// Point scale factor (dimensionless) and meridian convergence (rad) at a point. The convergence is
// the bearing of grid north clockwise from true north: positive east of the central meridian in the
// northern hemisphere (docs/method.md, "Grid and convergence").
struct projection_factors {
  double scale_factor = 1.0;
  double convergence = 0.0;
};

// A projected CRS. PROJ objects are created once per crs object and per thread (each thread has its
// own PJ_CONTEXT, created once); copies share them, so a crs is cheap to copy and safe to use from
// several threads at once. Northing and easting are always returned by name, whatever the CRS's
// axis order (EPSG:4549 is northing first).
class crs {
 public:
  // "EPSG:4549", any authority code PROJ knows, WKT, or a PROJ string ("+proj=tmerc ...").
  // Throws std::invalid_argument naming the definition if PROJ does not know it or it is not a
  // projected CRS.
  static crs from_definition(std::string_view definition);
  // The CGCS2000 3-degree Gauss-Kruger zone of docs/method.md, Eq. 1b at (lat, lon): central
  // meridian floor((lon + 1.5) / 3) * 3, k0 = 1, false easting 500 000 m (EPSG:4534..4554 where one
  // exists). Throws std::invalid_argument for a latitude outside [-90, 90] or a non-finite input.
  static crs cgcs2000_zone(double lat_deg, double lon_deg);
  // A site's grid: its `definition` when one is given (from_definition), else the CGCS2000 zone
  // of its (lat, lon). The one rule for every program (service, simulator, CLI).
  static crs of_site(std::string_view definition, double lat_deg, double lon_deg);
  // Eq. 1b alone.
  static double zone_central_meridian_deg(double lon_deg);

  double central_meridian_deg() const;
  std::string name() const;        // PROJ's name, e.g. "CGCS2000 / 3-degree Gauss-Kruger CM 120E"
  std::string definition() const;  // the text it was made from
  int epsg() const;                // EPSG code (PostGIS SRID), 0 if it has none
  // EPSG code of the geographic CRS it is projected from (4490, CGCS2000, for the Chinese zones),
  // 0 if PROJ knows none: the CRS of inverse()'s latitude and longitude.
  int geographic_epsg() const;

  // Geodetic -> grid. The returned height is ellipsoidal_height unchanged.
  grid_point forward(double lat_deg, double lon_deg, double ellipsoidal_height = 0.0) const;
  // Grid -> geodetic on the CRS's own datum, through PROJ's inverse (for a transverse Mercator
  // its default, the exact Poder/Engsager algorithm: round trips agree to well under 1e-9 deg).
  geodetic inverse(double northing, double easting) const;
  // Exact point scale factor and meridian convergence (PROJ's proj_factors).
  projection_factors factors(double lat_deg, double lon_deg) const;

  struct impl;

 private:
  explicit crs(std::shared_ptr<const impl> state);
  std::shared_ptr<const impl> impl_;
};

// docs/method.md, Eq. 1a: gamma = (L - L0) * sin B, the first-order convergence, rad.
double convergence_approx(double lat_deg, double lon_deg, double central_meridian_deg);

}  // namespace gyrorts::geo

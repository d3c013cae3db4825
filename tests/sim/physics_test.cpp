// physics_test.cpp: the true sight is what geo's forward reductions turn back into the truth; tilt,
// resolution and faces.
#include "drivers/sim/physics.hpp"
#include "sim_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gyrorts::sim {
namespace {

// The service's forward chain (docs/method.md, Eq. 8) with geo's reduction functions.
geo::grid_point forward(const geo::grid_point& station, double omega, double instrument_height,
                        double reflector_height, const true_sight& s,
                        const geo::reduction_params& p) {
  const double d = geo::grid_distance(geo::horizontal_distance(s.slope, s.v), p);
  const double alpha = s.hz + omega;
  return {station.northing + d * std::cos(alpha), station.easting + d * std::sin(alpha),
          station.height +
              geo::height_difference(s.slope, s.v, instrument_height, reflector_height, p)};
}

TEST(Physics, SightInvertsTheServicesReductionsExactly) {
  const site_params site{"EPSG:4548", 39.5, 116.8, -480.0, 0.13, 6371000.0};
  const site_geodesy geodesy(site);
  const geo::grid_point station{4374000.0, 482800.0, -468.0};
  const auto params = geodesy.reduction_at(station);
  EXPECT_GT(params.grid_scale, 1.0);  // 17 km west of the central meridian
  for (const auto& target : {geo::grid_point{4374034.641, 482820.0, -467.5},
                             geo::grid_point{4373850.0, 482700.0, -480.0},
                             geo::grid_point{4374000.5, 482799.0, -460.0}}) {
    for (const double omega : {0.1, 3.0, 6.2}) {
      const auto s = sight_between(station, omega, 0.21, target, 1.3, params);
      const auto back = forward(station, omega, 0.21, 1.3, s, params);
      EXPECT_NEAR(back.northing, target.northing, 1e-9);
      EXPECT_NEAR(back.easting, target.easting, 1e-9);
      EXPECT_NEAR(back.height, target.height, 1e-9);
      EXPECT_GE(s.hz, 0.0);
      EXPECT_LT(s.hz, geo::two_pi);
    }
  }
}

TEST(Physics, ProjectionFactorsComeFromTheCrs) {
  const site_params site{"EPSG:4548", 39.5, 116.8, 0.0, 0.13, 6371000.0};
  const site_geodesy geodesy(site);
  const geo::grid_point at{4374000.0, 482800.0, 0.0};
  const auto crs = geo::crs::from_definition("EPSG:4548");
  const auto ll = crs.inverse(at.northing, at.easting);
  const auto f = crs.factors(ll.lat_deg, ll.lon_deg);
  EXPECT_EQ(geodesy.factors_at(at).convergence, f.convergence);
  EXPECT_EQ(geodesy.factors_at(at).scale_factor, f.scale_factor);
  // West of the central meridian in the north: grid north lies west of true north.
  EXPECT_LT(f.convergence, 0.0);
  EXPECT_NEAR(geo::rad_to_arcsec(f.convergence),
              geo::rad_to_arcsec(geo::convergence_approx(ll.lat_deg, ll.lon_deg, 117.0)), 1.0);
  // Without a CRS, the CGCS2000 zone of lat/lon (Eq. 1b) is the same projection here.
  const site_geodesy zone({"", 39.5, 116.8, 0.0, 0.13, 6371000.0});
  EXPECT_NEAR(zone.factors_at(at).convergence, f.convergence, 1e-12);
}

TEST(Physics, InclineResolvesTheTiltAlongAndAcrossTheSight) {
  const double tx = 1e-3, ty = -2e-4;
  const auto i0 = incline_at(tx, ty, 0.0);
  EXPECT_NEAR(i0.length, tx, 1e-15);
  EXPECT_NEAR(i0.cross, ty, 1e-15);
  const auto i90 = incline_at(tx, ty, geo::pi / 2.0);
  EXPECT_NEAR(i90.length, ty, 1e-15);
  EXPECT_NEAR(i90.cross, -tx, 1e-15);
  // The magnitude does not depend on the direction.
  const auto i = incline_at(tx, ty, 1.234);
  EXPECT_NEAR(std::hypot(i.cross, i.length), std::hypot(tx, ty), 1e-15);
  const auto e = tilt_error({1e-4, 2e-4}, geo::pi / 2.0 - 0.1);
  EXPECT_NEAR(e.v, 2e-4, 1e-15);
  EXPECT_NEAR(e.hz, 1e-4 * std::tan(0.1), 1e-15);  // cot(v) = tan(theta)
  EXPECT_NEAR(tilt_error({1e-4, 0.0}, geo::pi / 2.0).hz, 0.0, 1e-15);
}

TEST(Physics, QuantizeAndFaceTwo) {
  EXPECT_NEAR(quantize(1.23456, 0.001), 1.235, 1e-12);
  EXPECT_EQ(quantize(1.23456, 0.0), 1.23456);
  double hz = 0.5, v = 1.4;
  to_face_two(hz, v);
  EXPECT_NEAR(hz, 0.5 + geo::pi, 1e-15);
  EXPECT_NEAR(v, geo::two_pi - 1.4, 1e-15);
  to_face_two(hz, v);
  EXPECT_NEAR(hz, 0.5, 1e-15);
  EXPECT_NEAR(v, 1.4, 1e-15);
}

}  // namespace
}  // namespace gyrorts::sim

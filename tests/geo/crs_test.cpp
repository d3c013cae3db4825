// crs_test.cpp: the CRS layer against GeographicLib's exact transverse Mercator (tm-reference.csv).
#include "geo/crs.hpp"
#include "geo/angles.hpp"
#include "tests/geo/test_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace gyrorts::geo {
namespace {

std::string scientific(double value) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << value;
  return out.str();
}

struct reference_point {
  double lat, lon, cm, northing, easting, convergence_arcsec, scale;
};

std::vector<reference_point> reference_points() {
  std::vector<reference_point> out;
  for (const auto& row : test::read_reference_csv("tm-reference.csv")) {
    out.push_back({test::number(row, "lat_deg"), test::number(row, "lon_deg"),
                   test::number(row, "central_meridian_deg"), test::number(row, "northing_m"),
                   test::number(row, "easting_m"), test::number(row, "convergence_arcsec"),
                   test::number(row, "scale_factor")});
  }
  return out;
}

TEST(Crs, ReferenceFileHasAllPoints) {
  EXPECT_EQ(reference_points().size(), 202u);
}

TEST(Crs, ZoneOfEq1bMatchesReference) {
  for (const reference_point& p : reference_points()) {
    EXPECT_EQ(crs::zone_central_meridian_deg(p.lon), p.cm) << p.lat << "," << p.lon;
  }
  // Zone edges: 118.5 E belongs to the 120 E zone, just below it to 117 E.
  EXPECT_EQ(crs::zone_central_meridian_deg(118.5), 120.0);
  EXPECT_EQ(crs::zone_central_meridian_deg(118.4999999), 117.0);
}

TEST(Crs, GridCoordinatesConvergenceAndScaleMatchGeographicLib) {
  double worst_position = 0.0;
  double worst_convergence = 0.0;
  double worst_scale = 0.0;
  for (const reference_point& p : reference_points()) {
    const crs zone = crs::cgcs2000_zone(p.lat, p.lon);
    ASSERT_EQ(zone.central_meridian_deg(), p.cm);
    const grid_point g = zone.forward(p.lat, p.lon);
    const projection_factors f = zone.factors(p.lat, p.lon);
    const double dpos = std::hypot(g.northing - p.northing, g.easting - p.easting);
    const double dconv = std::abs(rad_to_arcsec(f.convergence) - p.convergence_arcsec);
    const double dscale = std::abs(f.scale_factor - p.scale);
    EXPECT_LT(dpos, 0.001) << p.lat << "," << p.lon;
    EXPECT_LT(dconv, 0.001) << p.lat << "," << p.lon;
    // The reference prints 12 decimals; PROJ differentiates numerically (about 1e-10).
    EXPECT_LT(dscale, 1e-9) << p.lat << "," << p.lon;
    worst_position = std::max(worst_position, dpos);
    worst_convergence = std::max(worst_convergence, dconv);
    worst_scale = std::max(worst_scale, dscale);
  }
  RecordProperty("worst_position_m", scientific(worst_position));
  RecordProperty("worst_convergence_arcsec", scientific(worst_convergence));
  RecordProperty("worst_scale", scientific(worst_scale));
}

TEST(Crs, InverseReturnsTheReferenceLatLon) {
  for (const reference_point& p : reference_points()) {
    const crs zone = crs::cgcs2000_zone(p.lat, p.lon);
    const geodetic back = zone.inverse(p.northing, p.easting);
    // 1e-8 degrees is about 1 mm.
    EXPECT_NEAR(back.lat_deg, p.lat, 1e-8);
    EXPECT_NEAR(back.lon_deg, p.lon, 1e-8);
  }
}

TEST(Crs, Epsg4549IsNorthingFirstButReturnedByName) {
  const crs c = crs::from_definition("EPSG:4549");
  EXPECT_EQ(c.epsg(), 4549);
  EXPECT_EQ(c.central_meridian_deg(), 120.0);
  EXPECT_NE(c.name().find("120E"), std::string::npos) << c.name();
  for (const reference_point& p : reference_points()) {
    if (p.cm != 120.0) continue;
    const grid_point g = c.forward(p.lat, p.lon, 12.5);
    EXPECT_NEAR(g.northing, p.northing, 0.001);
    EXPECT_NEAR(g.easting, p.easting, 0.001);
    EXPECT_EQ(g.height, 12.5);
  }
}

TEST(Crs, ZoneCrsCarriesItsEpsgCode) {
  // EPSG:4534 is CM 75E and the codes step by one zone up to EPSG:4554, CM 135E.
  EXPECT_EQ(crs::cgcs2000_zone(40.0, 75.2).epsg(), 4534);
  EXPECT_EQ(crs::cgcs2000_zone(35.0, 121.0).epsg(), 4549);
  EXPECT_EQ(crs::cgcs2000_zone(47.0, 134.9).epsg(), 4554);
  // Outside the EPSG range the zone is a PROJ string with the same parameters.
  const crs west = crs::cgcs2000_zone(40.0, 71.0);
  EXPECT_EQ(west.central_meridian_deg(), 72.0);
  EXPECT_NEAR(west.forward(40.0, 72.0).easting, 500000.0, 1e-6);
}

// A site with a definition takes it; without, its CGCS2000 zone (Eq. 1b: 117.37 E -> CM 117 E,
// EPSG:4548; 118.6 E -> CM 120 E, EPSG:4549).
TEST(Crs, ASiteIsItsDefinitionElseItsZone) {
  EXPECT_EQ(crs::of_site("", 34.5, 117.37).epsg(), 4548);
  EXPECT_EQ(crs::of_site("", 34.5, 118.6).epsg(), 4549);
  EXPECT_EQ(crs::of_site("EPSG:4549", 34.5, 117.37).epsg(), 4549);
  EXPECT_THROW(crs::of_site("EPSG:0", 34.5, 117.37), std::invalid_argument);
}

TEST(Crs, ProjStringEqualsEpsgDefinition) {
  const crs by_code = crs::from_definition("EPSG:4549");
  const crs by_string =
      crs::from_definition("+proj=tmerc +lat_0=0 +lon_0=120 +k=1 +x_0=500000 +y_0=0 +ellps=GRS80");
  EXPECT_EQ(by_string.central_meridian_deg(), 120.0);
  const grid_point a = by_code.forward(31.2, 121.3);
  const grid_point b = by_string.forward(31.2, 121.3);
  EXPECT_NEAR(a.northing, b.northing, 1e-6);
  EXPECT_NEAR(a.easting, b.easting, 1e-6);
}

TEST(Crs, UnknownOrWrongDefinitionsThrowNamingThem) {
  try {
    (void)crs::from_definition("EPSG:99999");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("EPSG:99999"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)crs::from_definition("EPSG:4490"), std::invalid_argument);  // geographic
  EXPECT_THROW((void)crs::from_definition("not a crs"), std::invalid_argument);
  EXPECT_THROW((void)crs::cgcs2000_zone(91.0, 120.0), std::invalid_argument);
  EXPECT_THROW((void)crs::cgcs2000_zone(std::nan(""), 120.0), std::invalid_argument);
}

// The third-order term of the convergence series (Krakiwsky / Bugayevskiy), written out here so
// the test bounds Eq. 1a's error independently of PROJ:
// gamma = l sinB [1 + l^2 cos^2B (1 + 3 eta^2 + 2 eta^4) / 3 + O(l^4)], eta^2 = e'^2 cos^2B.
double convergence_third_order(double lat_deg, double l) {
  const double f = 1.0 / 298.257222101;
  const double e2 = f * (2.0 - f);
  const double ep2 = e2 / (1.0 - e2);
  const double b = deg_to_rad(lat_deg);
  const double eta2 = ep2 * std::cos(b) * std::cos(b);
  return l * l * l * std::sin(b) * std::cos(b) * std::cos(b) *
         (1.0 + 3.0 * eta2 + 2.0 * eta2 * eta2) / 3.0;
}

TEST(Crs, Eq1aDiffersFromExactConvergenceByTheThirdOrderTerm) {
  double worst = 0.0;
  for (const reference_point& p : reference_points()) {
    const double l = deg_to_rad(p.lon - p.cm);
    const double approx = convergence_approx(p.lat, p.lon, p.cm);
    EXPECT_NEAR(approx, l * std::sin(deg_to_rad(p.lat)), 1e-15);
    const double exact = arcsec_to_rad(p.convergence_arcsec);
    const double diff = exact - approx;
    // The difference is the third-order term up to fifth-order (l^5 < 1.3e-8 rad * 1e-3).
    EXPECT_NEAR(rad_to_arcsec(diff), rad_to_arcsec(convergence_third_order(p.lat, l)), 0.001)
        << p.lat << "," << p.lon;
    worst = std::max(worst, std::abs(rad_to_arcsec(diff)));
  }
  // docs/method.md, "Grid and convergence": up to about 0.5" at a zone's edge.
  EXPECT_GT(worst, 0.1);
  EXPECT_LT(worst, 1.0);
  RecordProperty("worst_eq1a_error_arcsec", std::to_string(worst));
}

TEST(Crs, CopiesAndThreadsShareOneDefinition) {
  const crs zone = crs::cgcs2000_zone(35.0, 121.0);
  const grid_point expected = zone.forward(35.1, 121.2);
  std::vector<std::thread> threads;
  std::vector<int> failures(4, 0);
  for (std::size_t t = 0; t < failures.size(); ++t) {
    threads.emplace_back([&, t] {
      const crs copy = zone;  // shares state; this thread builds its own PJ objects
      for (int i = 0; i < 200; ++i) {
        const grid_point g = copy.forward(35.1, 121.2);
        if (g.northing != expected.northing || g.easting != expected.easting) ++failures[t];
        const geodetic back = copy.inverse(g.northing, g.easting);
        if (std::abs(back.lat_deg - 35.1) > 1e-9) ++failures[t];
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int f : failures) EXPECT_EQ(f, 0);
}

}  // namespace
}  // namespace gyrorts::geo

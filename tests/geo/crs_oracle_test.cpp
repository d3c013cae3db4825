// crs_oracle_test.cpp: crs::inverse over grid points spread across every CGCS2000 3-degree zone
// and the shipped sites, against GeographicLib's TransverseMercatorProj run as a child process.
#include "geo/crs.hpp"
#include "tests/support/geographiclib_oracle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace gyrorts::geo {
namespace {

constexpr double tolerance_deg = 1e-9;

// A grid over the zone's useful extent: northings from 18 deg N to 54 deg N (China's latitudes),
// eastings 170 km either side of the central meridian (beyond the 1.5 deg edge at 18 deg N).
std::vector<std::pair<double, double>> grid_across_zone() {
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i <= 12; ++i)
    for (int j = 0; j <= 12; ++j)
      out.emplace_back(1.99e6 + i * (5.98e6 - 1.99e6) / 12.0,
                       500000.0 - 170000.0 + j * 340000.0 / 12.0);
  // Odd points: a millimetre off round numbers, the central meridian itself, the equator.
  out.emplace_back(3789012.3456789, 512345.6789012);
  out.emplace_back(4401234.001, 500000.0);
  out.emplace_back(0.0, 623456.789);
  return out;
}

// Each point through crs::inverse and through the oracle; the worst difference in degrees.
void expect_agreement(const crs& c, const test::tm_zone& zone,
                      const std::vector<std::pair<double, double>>& points) {
  const auto oracle = test::oracle_inverse(zone, points);
  double worst = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto g = c.inverse(points[i].first, points[i].second);
    const double d =
        std::max(std::abs(g.lat_deg - oracle[i].lat_deg), std::abs(g.lon_deg - oracle[i].lon_deg));
    worst = std::max(worst, d);
    EXPECT_LT(d, tolerance_deg) << c.definition() << " N " << points[i].first << " E "
                                << points[i].second << ": PROJ " << g.lat_deg << ", " << g.lon_deg
                                << " GeographicLib " << oracle[i].lat_deg << ", "
                                << oracle[i].lon_deg;
  }
  std::ostringstream text;
  text << std::scientific << std::setprecision(2) << worst;
  ::testing::Test::RecordProperty(c.definition() + " worst deg", text.str());
}

TEST(crs_oracle, every_cgcs2000_zone_across_its_extent) {
  const auto points = grid_across_zone();
  for (int cm = 75; cm <= 135; cm += 3) {
    const crs c = crs::cgcs2000_zone(35.0, cm);
    ASSERT_EQ(c.epsg(), 4534 + (cm - 75) / 3);
    EXPECT_EQ(c.geographic_epsg(), 4490) << c.name();
    expect_agreement(c, {static_cast<double>(cm)}, points);
  }
}

TEST(crs_oracle, the_shipped_sites_and_their_faces) {
  // config/demo-face.json and config/paper-2023.json: EPSG:4548 (CM 117E) at their lat/lon,
  // points in a 4 km square about each site.
  for (const auto& [lat, lon] : {std::pair{39.5, 116.8}, std::pair{34.2167, 117.1433}}) {
    const crs c = crs::of_site("EPSG:4548", lat, lon);
    const auto centre = c.forward(lat, lon);
    std::vector<std::pair<double, double>> points;
    for (int i = -10; i <= 10; ++i)
      for (int j = -10; j <= 10; ++j)
        points.emplace_back(centre.northing + 200.0 * i + 0.1234, centre.easting + 200.0 * j);
    expect_agreement(c, {117.0}, points);
  }
}

TEST(crs_oracle, a_zone_outside_the_epsg_range_and_a_proj_string) {
  // 141E has no EPSG code: the zone is a PROJ string on GRS80 (its flattening equals CGCS2000's
  // to 1e-12, far below the tolerance).
  const crs east = crs::cgcs2000_zone(45.0, 141.2);
  EXPECT_EQ(east.epsg(), 0);
  expect_agreement(east, {141.0}, grid_across_zone());
  // A non-unit scale and false northing, given as a PROJ string.
  const crs custom = crs::from_definition(
      "+proj=tmerc +lat_0=0 +lon_0=114 +k=0.9996 +x_0=500000 +y_0=-10000 +ellps=GRS80 +units=m");
  expect_agreement(custom, {114.0, 0.9996, 500000.0, -10000.0}, grid_across_zone());
}

TEST(crs_oracle, inverse_agrees_from_several_threads_at_once) {
  // Each thread has its own PROJ context: the same answers as the oracle from four at once.
  const crs c = crs::from_definition("EPSG:4548");
  const auto points = grid_across_zone();
  const auto oracle = test::oracle_inverse({117.0}, points);
  std::vector<int> bad(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 20; ++round)
        for (std::size_t i = 0; i < points.size(); ++i) {
          const auto g = c.inverse(points[i].first, points[i].second);
          if (std::abs(g.lat_deg - oracle[i].lat_deg) >= tolerance_deg ||
              std::abs(g.lon_deg - oracle[i].lon_deg) >= tolerance_deg)
            ++bad[static_cast<std::size_t>(t)];
        }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(bad[static_cast<std::size_t>(t)], 0) << "thread " << t;
}

}  // namespace
}  // namespace gyrorts::geo

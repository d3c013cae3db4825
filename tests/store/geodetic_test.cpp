// geodetic_test.cpp: the store's geodetic columns: stored as given, NULL when unknown and then
// filled in by the writer from the grid (checked against GeographicLib's TransverseMercatorProj),
// and the GIS views fixes_grid and fixes_geographic in their SRIDs.
#include "geo/crs.hpp"
#include "service/station/station.hpp"
#include "service/store/fix_writer.hpp"
#include "service/store/queries.hpp"
#include "tests/store/test_support.hpp"
#include "tests/support/geographiclib_oracle.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gyrorts::store_test {
namespace {

using namespace std::chrono_literals;
using service::store::fix_writer;
using service::store::writer_options;

class Geodetic : public ::testing::Test {
 protected:
  void SetUp() override { migrate(db.url()); }
  writer_options options(bool with_geodetic) const {
    writer_options o;
    o.db_url = db.url();
    o.journal_dir = journal.path();
    o.srid = grid.epsg();
    o.geographic_srid = grid.geographic_epsg();
    o.batch_interval = 20ms;
    o.reconnect_interval = 100ms;
    if (with_geodetic)
      o.geodetic = [model = service::site_model{grid, {}, 0.0, 3.25}](const geo::grid_point& p) {
        return model.geodetic_of(p);
      };
    return o;
  }
  const geo::crs grid = geo::crs::from_definition("EPSG:4548");  // CM 117E, as the shipped sites
  scratch_db db;
  temp_dir journal;
};

TEST_F(Geodetic, UnknownPositionsAreStoredNullThenFilledInFromTheGrid) {
  std::vector<service::fix> fixes;
  for (int i = 1; i <= 30; ++i) {
    auto f = make_fix("st-1", i);
    f.geodetic = {};  // as journalled by an earlier release, or stored before migration 0004
    fixes.push_back(f);
  }
  {
    fix_writer w(options(false));
    for (const auto& f : fixes) w.submit(f);
    ASSERT_TRUE(w.wait_idle(10s));
  }
  EXPECT_EQ(query_value(db.url(), "SELECT count(*) FROM fixes WHERE latitude IS NULL"), "30");
  {
    fix_writer w(options(true));
    // The backfill runs after the writer's next round; one more fix gives it one.
    w.submit(make_fix("st-1", 31));
    ASSERT_TRUE(w.wait_idle(10s));
    for (int i = 0; i < 100; ++i) {
      if (query_value(db.url(), "SELECT count(*) FROM fixes WHERE latitude IS NULL") == "0") break;
      std::this_thread::sleep_for(50ms);
    }
  }
  EXPECT_EQ(query_value(db.url(), "SELECT count(*) FROM fixes WHERE latitude IS NULL"), "0");
  std::vector<std::pair<double, double>> points;
  for (const auto& f : fixes) points.emplace_back(f.position.northing, f.position.easting);
  const auto oracle = test::oracle_inverse({117.0}, points);
  service::store::query_client q(db.url());
  const auto stored = q.fixes_since("st-1", 0, 100);
  ASSERT_EQ(stored.size(), 31u);
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    EXPECT_NEAR(stored[i].geodetic.latitude, oracle[i].lat_deg, 1e-9) << i;
    EXPECT_NEAR(stored[i].geodetic.longitude, oracle[i].lon_deg, 1e-9) << i;
    EXPECT_EQ(stored[i].geodetic.ellipsoidal_height, fixes[i].position.height + 3.25) << i;
  }
  // The fix that came with its own geodetic position keeps it as given.
  EXPECT_EQ(stored[30].geodetic.latitude, make_fix("st-1", 31).geodetic.latitude);
}

TEST_F(Geodetic, TheViewsCarryTheGridAndTheGeographicSrid) {
  {
    fix_writer w(options(true));
    for (int i = 1; i <= 5; ++i) w.submit(make_fix("st-1", i));
    ASSERT_TRUE(w.wait_idle(10s));
  }
  EXPECT_EQ(grid.geographic_epsg(), 4490);
  EXPECT_EQ(query_value(db.url(),
                        "SELECT srid || ' ' || type || ' ' || coord_dimension FROM geometry_columns"
                        " WHERE f_table_name = 'fixes_grid'"),
            "4548 POINT 3");
  EXPECT_EQ(query_value(db.url(),
                        "SELECT srid || ' ' || type || ' ' || coord_dimension FROM geometry_columns"
                        " WHERE f_table_name = 'fixes_geographic'"),
            "4490 POINT 3");
  // x = longitude, y = latitude, z = ellipsoidal height, exactly the stored columns.
  EXPECT_EQ(query_value(db.url(),
                        "SELECT bool_and(ST_X(geom) = longitude AND ST_Y(geom) = latitude AND"
                        " ST_Z(geom) = ellipsoidal_height)::text || ' ' || count(*)"
                        " FROM fixes_geographic"),
            "true 5");
  EXPECT_EQ(query_value(db.url(),
                        "SELECT bool_and(ST_X(geom) = easting AND ST_Y(geom) = northing)::text"
                        " FROM fixes_grid"),
            "true");
  // A second writer finds them as they should be and leaves them.
  const auto before =
      query_value(db.url(), "SELECT oid::text FROM pg_class WHERE relname = 'fixes_geographic'");
  {
    fix_writer w(options(true));
    w.submit(make_fix("st-1", 6));
    ASSERT_TRUE(w.wait_idle(10s));
  }
  EXPECT_EQ(
      query_value(db.url(), "SELECT oid::text FROM pg_class WHERE relname = 'fixes_geographic'"),
      before);
}

}  // namespace
}  // namespace gyrorts::store_test

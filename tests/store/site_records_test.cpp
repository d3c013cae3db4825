// site_records_test.cpp: the site tables written at start (read back with libpqxx), the list
// versions (numbering, who, what changed), which list a restart serves, and sites kept apart.
#include "app/site_start.hpp"
#include "service/records/site_rows_of.hpp"
#include "service/store/site_versions.hpp"
#include "service/store/store_error.hpp"
#include "tests/store/test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pqxx/pqxx>

namespace gyrorts::store_test {
namespace {

using nlohmann::json;
namespace store = service::store;

service::service_config demo_config() {
  return service::load_config(std::string(GYRORTS_SOURCE_DIR) + "/config/demo-face.json");
}

class SiteRecords : public ::testing::Test {
 protected:
  void SetUp() override { migrate(db.url()); }
  // Every row of a query as text fields.
  std::vector<std::vector<std::string>> rows(const std::string& sql) {
    pqxx::connection c(db.url());
    pqxx::read_transaction tx(c);
    std::vector<std::vector<std::string>> out;
    for (const auto& r : tx.exec(sql)) {
      std::vector<std::string> fields;
      for (const auto& f : r) fields.push_back(f.is_null() ? "NULL" : f.c_str());
      out.push_back(std::move(fields));
    }
    return out;
  }
  scratch_db db;
};

TEST_F(SiteRecords, AStartWritesTheConfigToTheSiteTablesAndAgainChangesNothing) {
  auto config = demo_config();
  const auto file = demo_config();
  const auto first = app::sync_site(db.url(), config, false);
  EXPECT_EQ(first.control_points_version, 1);
  EXPECT_EQ(first.targets_version, 1);
  EXPECT_TRUE(first.warnings.empty());

  const auto site = rows("SELECT id, lat_deg, lon_deg FROM sites");
  ASSERT_EQ(site.size(), 1u);
  EXPECT_EQ(site[0][0], file.site.id);
  EXPECT_DOUBLE_EQ(std::stod(site[0][1]), file.site.lat_deg);
  const auto stations =
      rows("SELECT site, id, instrument, instrument_height FROM stations ORDER BY id");
  ASSERT_EQ(stations.size(), file.stations.size());
  EXPECT_EQ(stations[0][0], file.site.id);
  EXPECT_EQ(stations[0][1], file.stations[0].id);
  EXPECT_EQ(stations[0][2], file.stations[0].id);
  EXPECT_DOUBLE_EQ(std::stod(stations[0][3]), file.stations[0].instrument_height);
  const auto instruments = rows("SELECT id, transport, address FROM instruments ORDER BY id");
  ASSERT_EQ(instruments.size(), file.stations.size());
  EXPECT_EQ(instruments[0][2], file.stations[0].instrument.host + ":" +
                                   std::to_string(file.stations[0].instrument.port));
  const auto cps = rows(
      "SELECT id, northing, easting, height, sigma_easting FROM control_points"
      " ORDER BY id");
  ASSERT_EQ(cps.size(), file.control_points.size());
  for (const auto& r : cps) {
    const auto* cp = file.find_control_point(r[0]);
    ASSERT_NE(cp, nullptr) << r[0];
    EXPECT_EQ(std::stod(r[1]), cp->northing);
    EXPECT_EQ(std::stod(r[2]), cp->easting);
    EXPECT_EQ(std::stod(r[3]), cp->height);
    EXPECT_EQ(std::stod(r[4]), cp->sigma.easting);
  }
  const auto targets = rows("SELECT id, prism_constant, region->>'half_width' FROM targets");
  ASSERT_EQ(targets.size(), file.targets.size());
  EXPECT_EQ(targets[0][0], file.targets[0].id);
  EXPECT_EQ(std::stod(targets[0][2]), file.targets[0].region.half_width);
  const auto versions = rows(
      "SELECT kind, version, changed_by, source FROM site_list_versions"
      " ORDER BY kind, version");
  ASSERT_EQ(versions.size(), 2u);
  EXPECT_EQ(versions[0], (std::vector<std::string>{"control_points", "1", "config", "config"}));
  EXPECT_EQ(versions[1], (std::vector<std::string>{"targets", "1", "config", "config"}));

  auto again = demo_config();
  const auto second = app::sync_site(db.url(), again, false);
  EXPECT_EQ(second.control_points_version, 1);
  EXPECT_TRUE(second.warnings.empty());
  EXPECT_EQ(rows("SELECT count(*) FROM site_list_versions")[0][0], "2");
  EXPECT_EQ(rows("SELECT count(*) FROM control_points")[0][0],
            std::to_string(file.control_points.size()));
}

// An edit as a PUT stores it: the next version, the rows of the table replaced.
store::list_version put(const std::string& url, const service::service_config& config,
                        std::vector<service::control_point_config> list, const std::string& who) {
  store::list_version v;
  v.site = config.site.id;
  v.kind = "control_points";
  v.by = who;
  v.source = "api";
  v.changes_json = R"({"changed":[{"id":"edited","fields":["northing"]}]})";
  v.list_json = service::records::list_json(list).dump();
  return store::store_list_version(url, v, service::records::control_point_rows(list));
}

TEST_F(SiteRecords, AStoredEditIsServedAtTheNextStartAndSiteFromConfigTakesTheFile) {
  auto config = demo_config();
  app::sync_site(db.url(), config, false);
  auto edited = config.control_points;
  const std::string id = edited.at(0).id;
  const double file_northing = edited[0].northing;
  edited[0].northing = file_northing + 0.125;
  const auto stored = put(db.url(), config, edited, "surveyor Li");
  EXPECT_EQ(stored.version, 2);
  EXPECT_EQ(stored.by, "surveyor Li");
  EXPECT_EQ(std::stod(rows("SELECT northing FROM control_points WHERE id = '" + id + "'")[0][0]),
            file_northing + 0.125);

  auto restarted = demo_config();
  const auto start = app::sync_site(db.url(), restarted, false);
  EXPECT_EQ(start.control_points_version, 2);
  EXPECT_EQ(restarted.find_control_point(id)->northing, file_northing + 0.125);
  ASSERT_EQ(start.warnings.size(), 1u);
  EXPECT_NE(start.warnings[0].find(id + ": northing changed"), std::string::npos)
      << start.warnings[0];
  EXPECT_NE(start.warnings[0].find("by surveyor Li"), std::string::npos) << start.warnings[0];
  // The table keeps the stored edit, not the file's value.
  EXPECT_EQ(std::stod(rows("SELECT northing FROM control_points WHERE id = '" + id + "'")[0][0]),
            file_northing + 0.125);

  auto from_file = demo_config();
  const auto taken = app::sync_site(db.url(), from_file, true);
  EXPECT_EQ(taken.control_points_version, 3);
  EXPECT_EQ(from_file.find_control_point(id)->northing, file_northing);
  const auto versions = store::list_versions(db.url(), config.site.id, "control_points");
  ASSERT_EQ(versions.size(), 3u);
  EXPECT_EQ(versions[2].source, "config");
  EXPECT_EQ(json::parse(versions[2].changes_json)["changed"][0]["id"], id);
  EXPECT_LE(versions[1].at, versions[2].at);
  EXPECT_EQ(std::stod(rows("SELECT northing FROM control_points WHERE id = '" + id + "'")[0][0]),
            file_northing);
}

TEST_F(SiteRecords, AStoredListWithoutAUsedIdStopsTheStartUnlessTheFileIsTaken) {
  auto config = demo_config();
  app::sync_site(db.url(), config, false);
  const std::string used = config.stations.at(0).control_points.at(0);
  std::vector<service::control_point_config> without;
  for (const auto& cp : config.control_points)
    if (cp.id != used) without.push_back(cp);
  put(db.url(), config, without, "surveyor Li");
  auto restarted = demo_config();
  try {
    app::sync_site(db.url(), restarted, false);
    FAIL() << "started without " << used;
  } catch (const app::site_start_error& e) {
    EXPECT_NE(std::string(e.what()).find('"' + used + '"'), std::string::npos) << e.what();
  }
  auto from_file = demo_config();
  EXPECT_EQ(app::sync_site(db.url(), from_file, true).control_points_version, 3);
}

TEST_F(SiteRecords, TwoSitesKeepTheirOwnRowsAndVersions) {
  auto a = demo_config();
  auto b = demo_config();
  b.site.id = "other-face";
  auto extra = b.control_points.at(0);
  extra.id = "CP-X";
  extra.northing += 10.0;
  b.control_points.push_back(extra);
  app::sync_site(db.url(), a, false);
  app::sync_site(db.url(), b, false);
  EXPECT_EQ(rows("SELECT count(*) FROM control_points WHERE site = '" + a.site.id + "'")[0][0],
            std::to_string(a.control_points.size()));
  EXPECT_EQ(rows("SELECT count(*) FROM control_points WHERE site = 'other-face'")[0][0],
            std::to_string(b.control_points.size()));
  EXPECT_EQ(store::list_versions(db.url(), "other-face", "control_points").size(), 1u);
  EXPECT_EQ(store::list_versions(db.url(), a.site.id, "control_points").size(), 1u);
}

TEST_F(SiteRecords, AnUnreachableDatabaseStoresNothingAndThrows) {
  auto config = demo_config();
  store::list_version v;
  v.site = "site";
  v.kind = "control_points";
  v.by = "x";
  v.source = "api";
  EXPECT_THROW(store::store_list_version("postgresql://postgres@127.0.0.1:1/none", v,
                                         std::vector<store::control_point_row>{}),
               store::db_unavailable);
  EXPECT_THROW(app::sync_site("postgresql://postgres@127.0.0.1:1/none", config, false),
               store::db_unavailable);
}

}  // namespace
}  // namespace gyrorts::store_test

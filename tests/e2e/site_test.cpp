// site_test.cpp: control point edits that last through `gyrorts serve`: the site tables hold the
// config after a start, a PUT answered 200 survives a SIGKILL right after it, and a PUT while
// PostgreSQL is down is refused with 503 and changes nothing. Each test has a site id of its own
// (the tests share one database). Named *Kill*: the service must be a direct child.
#include "tests/e2e/e2e_harness.hpp"
#include "tests/e2e/own_cluster.hpp"

#include <pqxx/pqxx>

#include <cstdio>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

std::vector<std::vector<std::string>> rows(const std::string& url, const std::string& sql,
                                           const std::string& site) {
  pqxx::connection c(url);
  pqxx::read_transaction tx(c);
  std::vector<std::vector<std::string>> out;
  for (const auto& r : tx.exec_params(sql, site)) {
    std::vector<std::string> fields;
    for (const auto& f : r) fields.push_back(f.is_null() ? "NULL" : f.c_str());
    out.push_back(std::move(fields));
  }
  return out;
}

json control_points(std::uint16_t port) {
  const auto doc = http_get(port, "/api/v1/control_points", viewer_token).doc();
  return doc.at("control_points");
}

reply put_control_points(std::uint16_t port, const json& list) {
  return http_call(port, "PUT", "/api/v1/control_points", operator_token,
                   json{{"control_points", list}}.dump());
}

// Waits for a set-up of the station that used control point list `version` and the configured
// gyro constant.
bool setup_used(single_site& site, std::int64_t version) {
  return eventually(
      [&] {
        const auto doc =
            http_get(site.serve->port, "/api/v1/setups?station=" + site.station, viewer_token)
                .doc();
        for (const auto& s : doc["setups"])
          if (s["control_points_version"] == version && s["gyro_calibration"].is_null() &&
              s["gyro_constant_source"] == "config")
            return true;
        return false;
      },
      seconds(120), std::chrono::milliseconds(250));
}

TEST(E2ESiteKill, TheSiteTablesHoldTheConfigAndAPutSurvivesASigkillRightAfterIts200) {
  site_options o;
  const auto site_id = unique_id("site");
  o.site = {{"id", site_id}};
  single_site site(o);
  const auto url = db_url();
  const auto& file_cp = site.config["control_points"][0];

  // The start wrote the config (read with libpqxx).
  const auto cps = rows(url,
                        "SELECT id, northing, easting, height FROM control_points"
                        " WHERE site = $1",
                        site_id);
  ASSERT_EQ(cps.size(), 1u);
  EXPECT_EQ(cps[0][0], file_cp["id"]);
  EXPECT_EQ(std::stod(cps[0][1]), file_cp["northing"].get<double>());
  EXPECT_EQ(std::stod(cps[0][2]), file_cp["easting"].get<double>());
  EXPECT_EQ(std::stod(cps[0][3]), file_cp["height"].get<double>());
  const auto stations =
      rows(url, "SELECT id, instrument_height FROM stations WHERE site = $1", site_id);
  ASSERT_EQ(stations.size(), 1u);
  EXPECT_EQ(stations[0][0], site.station);
  EXPECT_EQ(std::stod(stations[0][1]),
            site.config["stations"][0]["instrument_height"].get<double>());
  const auto instruments = rows(url, "SELECT address FROM instruments WHERE site = $1", site_id);
  ASSERT_EQ(instruments.size(), 1u);
  EXPECT_EQ(instruments[0][0], "127.0.0.1:" + std::to_string(site.sim.geocom_port));
  const auto targets = rows(url, "SELECT id FROM targets WHERE site = $1", site_id);
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0][0], site.target);
  EXPECT_EQ(rows(url, "SELECT sites.id FROM sites WHERE id = $1", site_id).size(), 1u);

  // The first set-up used version 1 (the file's list) and the configured gyro constant.
  EXPECT_TRUE(setup_used(site, 1)) << "no set-up with control point version 1";

  // Edit, then SIGKILL as soon as the 200 is read.
  auto list = control_points(site.serve->port);
  ASSERT_EQ(list.size(), 1u);
  const double edited = file_cp["northing"].get<double>() + 0.0375;
  list[0]["northing"] = edited;
  const auto reply = put_control_points(site.serve->port, list);
  ASSERT_EQ(reply.status, 200) << reply.body;
  EXPECT_EQ(site.serve->kill(), 128 + SIGKILL);

  site.start();
  const auto served = control_points(site.serve->port);
  ASSERT_EQ(served.size(), 1u);
  EXPECT_EQ(served[0]["northing"].get<double>(), edited);
  const auto history =
      http_get(site.serve->port, "/api/v1/control_points/history", viewer_token).doc();
  const auto& versions = history.at("versions");
  ASSERT_EQ(versions.size(), 2u) << history.dump();
  EXPECT_EQ(versions[0]["version"], 1);
  EXPECT_EQ(versions[0]["source"], "config");
  EXPECT_EQ(versions[1]["version"], 2);
  EXPECT_EQ(versions[1]["by"], "e2e operator");
  EXPECT_EQ(versions[1]["source"], "api");
  EXPECT_EQ(versions[1]["changes"]["changed"][0]["id"], file_cp["id"]);
  EXPECT_EQ(versions[1]["changes"]["changed"][0]["fields"], json::array({"northing"}));
  EXPECT_EQ(versions[1]["control_points"][0]["northing"].get<double>(), edited);
  EXPECT_EQ(
      std::stod(rows(url, "SELECT northing FROM control_points WHERE site = $1", site_id)[0][0]),
      edited);
  // The restarted station set up again, on the edited list.
  EXPECT_TRUE(setup_used(site, 2)) << "no set-up with control point version 2";
  EXPECT_EQ(site.serve->stop(), 0);
}

TEST(E2ESite, APutWhilePostgresIsDownIs503AndChangesNothing) {
  ASSERT_FALSE(env("GYRORTS_PG_DIR").empty()) << "GYRORTS_PG_DIR must be set (scripts/test)";
  // LeakSanitizer: the known libpqxx 6.4 leak of a statement whose server died (docs/storage.md,
  // "Known limits"), as the outage test suppresses it.
  scratch_dir files;
  const auto suppressions = files / "lsan.supp";
  std::ofstream(suppressions) << "leak:PQmakeEmptyPGresult\nleak:libpq.so.5\n";
  const auto lsan = env("LSAN_OPTIONS");
  own_cluster cluster("site");
  site_options o;
  o.url = cluster.url;
  o.site = {{"id", unique_id("site")}};
  o.serve_env = {
      {"LSAN_OPTIONS", (lsan.empty() ? "" : lsan + ":") + "suppressions=" + suppressions.string()}};
  single_site site(o);
  const auto port = site.serve->port;
  const auto before = control_points(port);
  ASSERT_EQ(before.size(), 1u);

  pg("stop", cluster.dir);
  auto edited = before;
  edited[0]["northing"] = before[0]["northing"].get<double>() + 1.5;
  const auto reply = put_control_points(port, edited);
  EXPECT_EQ(reply.status, 503) << reply.body;
  EXPECT_EQ(reply.error_code(), "db_unavailable") << reply.body;
  EXPECT_EQ(control_points(port), before);

  ASSERT_EQ(pg("start", cluster.dir), cluster.url);
  EXPECT_EQ(control_points(port), before);
  const auto history = http_get(port, "/api/v1/control_points/history", viewer_token).doc();
  ASSERT_EQ(history.at("versions").size(), 1u) << history.dump();
  EXPECT_EQ(history["versions"][0]["source"], "config");
  // Restarted on the database that came back: still the list from before.
  EXPECT_EQ(site.serve->stop(), 0);
  site.start();
  EXPECT_EQ(control_points(site.serve->port), before);
}

}  // namespace
}  // namespace gyrorts::e2e

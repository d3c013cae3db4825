// geodetic_test.cpp: latitude, longitude and ellipsoidal height of every fix on the stream, in
// /tracks, in PostgreSQL and in GeoJSON, against GeographicLib's TransverseMercatorProj; ogrinfo
// (GDAL) reads both GeoJSON forms and the PostGIS views.
#include "tests/e2e/e2e_harness.hpp"
#include "tests/support/geographiclib_oracle.hpp"

#include <pqxx/pqxx>

#include <cmath>
#include <map>
#include <regex>
#include <sstream>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

constexpr double tolerance_deg = 1e-9;
constexpr double geoid_separation = -8.75;  // m, any value will do: it is added as it stands
const test::tm_zone zone_117{117.0};        // EPSG:4548 of config/demo-face.json

struct grid_fix {
  double northing = 0, easting = 0, height = 0;
};

struct geodetic_fix {
  double latitude = 0, longitude = 0, ellipsoidal_height = 0;
};

// Checks each geodetic fix against the oracle's answer for its own grid coordinates.
void expect_oracle(const std::map<std::int64_t, grid_fix>& grid,
                   const std::map<std::int64_t, geodetic_fix>& geodetic, const std::string& where) {
  ASSERT_EQ(geodetic.size(), grid.size()) << where;
  std::vector<std::pair<double, double>> points;
  for (const auto& [seq, g] : grid) points.emplace_back(g.northing, g.easting);
  const auto oracle = test::oracle_inverse(zone_117, points);
  std::size_t i = 0;
  for (const auto& [seq, g] : grid) {
    const auto it = geodetic.find(seq);
    ASSERT_NE(it, geodetic.end()) << where << ": no seq " << seq;
    EXPECT_NEAR(it->second.latitude, oracle[i].lat_deg, tolerance_deg) << where << " seq " << seq;
    EXPECT_NEAR(it->second.longitude, oracle[i].lon_deg, tolerance_deg) << where << " seq " << seq;
    EXPECT_NEAR(it->second.ellipsoidal_height, g.height + geoid_separation, 1e-9)
        << where << " seq " << seq;
    ++i;
  }
}

// postgresql://user@host:port/db as a libpq key-value string for GDAL's PG: prefix.
std::string pg_keywords(const std::string& url) {
  static const std::regex form(R"(postgres(?:ql)?://([^@/:]+)(?::([^@/]*))?@([^:/]+):(\d+)/(.+))");
  std::smatch m;
  if (!std::regex_match(url, m, form)) throw std::runtime_error("unexpected database URL " + url);
  std::string out = "host=" + m[3].str() + " port=" + m[4].str() + " dbname=" + m[5].str() +
                    " user=" + m[1].str();
  if (m[2].matched) out += " password=" + m[2].str();
  return out;
}

// ogrinfo's standard output (a client the project did not write).
std::string ogrinfo(const scratch_dir& dir, std::vector<std::string> args) {
  args.insert(args.begin(), test::program_on_path("ogrinfo"));
  const auto out = dir / "ogrinfo.out";
  test::child_process tool({args, {}, test::output::file(out), test::output::inherit()});
  const auto status = tool.wait(std::chrono::seconds(60));
  EXPECT_TRUE(status && *status == 0) << "ogrinfo failed";
  return test::read_file(out);
}

// The seq attribute and the POINT Z of each feature ogrinfo printed, by seq.
std::map<std::int64_t, std::array<double, 3>> ogr_points(const std::string& text) {
  std::map<std::int64_t, std::array<double, 3>> out;
  std::istringstream in(text);
  std::string line;
  std::int64_t seq = -1;
  static const std::regex seq_line(R"(^\s+seq \((?:Integer|Integer64|Real)\) = (\d+)\s*$)");
  static const std::regex point_line(R"(^\s+POINT Z \(([^ ]+) ([^ ]+) ([^ )]+)\)\s*$)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (line.rfind("OGRFeature(", 0) == 0) seq = -1;
    if (std::regex_match(line, m, seq_line)) seq = std::stoll(m[1].str());
    if (std::regex_match(line, m, point_line) && seq >= 0)
      out[seq] = {std::stod(m[1].str()), std::stod(m[2].str()), std::stod(m[3].str())};
  }
  return out;
}

std::string summary_value(const std::string& text, const std::string& key) {
  const auto at = text.find(key + ": ");
  if (at == std::string::npos) return "";
  const auto start = at + key.size() + 2;
  return text.substr(start, text.find('\n', start) - start);
}

TEST(E2EGeodetic, EveryOutputAgreesWithGeographicLib) {
  site_options o;
  o.site = {{"geoid_separation", geoid_separation}};
  single_site site(o);
  const auto port = site.serve->port;
  ASSERT_TRUE(site.flowing(60, seconds(150))) << "never tracked 60 fixes";
  const auto cmd = "/api/v1/stations/" + site.station + "/commands";
  ASSERT_EQ(http_post(port, cmd, json{{"command", "manual"}}.dump(), operator_token).status, 200);
  ASSERT_EQ(http_post(port, cmd, json{{"command", "stop"}}.dump(), operator_token).status, 200);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto streamed = site.fixes();
  ASSERT_FALSE(streamed.empty());
  const auto last = streamed.back()["seq"].get<std::int64_t>();
  ASSERT_TRUE(stored_up_to(site.options.url, site.station, last, seconds(20)));

  // The stream: each fix's geodetic position from its own grid coordinates.
  std::map<std::int64_t, grid_fix> grid;
  std::map<std::int64_t, geodetic_fix> on_stream;
  for (const auto& f : streamed) {
    const auto seq = f["seq"].get<std::int64_t>();
    grid[seq] = {f["northing"], f["easting"], f["height"]};
    on_stream[seq] = {f["latitude"], f["longitude"], f["ellipsoidal_height"]};
    EXPECT_EQ(f["sigma"]["latitude"], f["sigma"]["northing"]);
    EXPECT_EQ(f["sigma"]["longitude"], f["sigma"]["easting"]);
    EXPECT_EQ(f["sigma"]["ellipsoidal_height"], f["sigma"]["height"]);
  }
  expect_oracle(grid, on_stream, "stream");

  // /tracks (from PostgreSQL): the same fixes, the same numbers.
  const std::string query = "target=" + site.target + "&station=" + site.station +
                            "&limit=100000&to=" + streamed.back()["t"].get<std::string>();
  const auto tracks = http_get(port, "/api/v1/tracks?" + query, viewer_token);
  ASSERT_EQ(tracks.status, 200) << tracks.body;
  std::map<std::int64_t, grid_fix> tracks_grid;
  std::map<std::int64_t, geodetic_fix> in_tracks;
  const auto tracks_doc = tracks.doc();
  for (const auto& f : tracks_doc["fixes"]) {
    const auto seq = f["seq"].get<std::int64_t>();
    if (!grid.contains(seq)) continue;
    tracks_grid[seq] = {f["northing"], f["easting"], f["height"]};
    in_tracks[seq] = {f["latitude"], f["longitude"], f["ellipsoidal_height"]};
  }
  expect_oracle(tracks_grid, in_tracks, "/tracks");

  // PostgreSQL's columns.
  std::map<std::int64_t, grid_fix> stored_grid;
  std::map<std::int64_t, geodetic_fix> stored;
  {
    pqxx::connection c(site.options.url);
    pqxx::nontransaction tx(c);
    for (const auto& r : tx.exec_params(
             "SELECT seq, northing, easting, height, latitude, longitude, ellipsoidal_height"
             " FROM fixes WHERE station = $1 AND seq <= $2",
             site.station, last)) {
      const auto seq = r[0].as<std::int64_t>();
      stored_grid[seq] = {r[1].as<double>(), r[2].as<double>(), r[3].as<double>()};
      stored[seq] = {r[4].as<double>(), r[5].as<double>(), r[6].as<double>()};
    }
  }
  expect_oracle(stored_grid, stored, "PostgreSQL");

  // GeoJSON, RFC 7946: ogrinfo reads [longitude, latitude, ellipsoidal height] in WGS 84 axes.
  const auto geo = http_get(port, "/api/v1/tracks?format=geojson&" + query, viewer_token);
  ASSERT_EQ(geo.status, 200) << geo.body;
  EXPECT_FALSE(geo.doc().contains("crs"));
  const auto geojson_path = site.dir / "tracks.geojson";
  write_json_file(geojson_path, geo.doc());
  const std::size_t n = geo.doc()["features"].size();
  ASSERT_EQ(n, tracks_doc["fixes"].size());
  {
    const auto info = ogrinfo(site.dir, {"-ro", "-so", "-al", geojson_path.string()});
    EXPECT_EQ(summary_value(info, "Feature Count"), std::to_string(n)) << info;
    EXPECT_EQ(summary_value(info, "Geometry"), "3D Point") << info;
    EXPECT_NE(info.find("WGS 84"), std::string::npos) << info;
    const auto points = ogr_points(ogrinfo(site.dir, {"-ro", "-q", "-al", geojson_path.string()}));
    std::map<std::int64_t, geodetic_fix> read;
    for (const auto& [seq, p] : points)
      if (grid.contains(seq)) read[seq] = {p[1], p[0], p[2]};
    expect_oracle(tracks_grid, read, "GeoJSON via ogrinfo");
  }

  // GeoJSON in the grid (format=geojson-grid): ogrinfo takes the named CRS and [E, N, H].
  const auto grid_geo = http_get(port, "/api/v1/tracks?format=geojson-grid&" + query, viewer_token);
  ASSERT_EQ(grid_geo.status, 200) << grid_geo.body;
  EXPECT_EQ(grid_geo.doc()["crs"]["properties"]["name"], "EPSG:4548");
  const auto grid_path = site.dir / "tracks-grid.geojson";
  write_json_file(grid_path, grid_geo.doc());
  {
    const auto info = ogrinfo(site.dir, {"-ro", "-so", "-al", grid_path.string()});
    EXPECT_EQ(summary_value(info, "Feature Count"), std::to_string(n)) << info;
    EXPECT_EQ(summary_value(info, "Geometry"), "3D Point") << info;
    EXPECT_NE(info.find("CGCS2000 / 3-degree Gauss-Kruger CM 117E"), std::string::npos) << info;
    const auto points = ogr_points(ogrinfo(site.dir, {"-ro", "-q", "-al", grid_path.string()}));
    ASSERT_EQ(points.size(), n);
    for (const auto& [seq, g] : tracks_grid) {
      const auto& p = points.at(seq);
      // ogrinfo prints 15 significant digits.
      EXPECT_NEAR(p[0], g.easting, 1e-8) << seq;
      EXPECT_NEAR(p[1], g.northing, 1e-8) << seq;
      EXPECT_NEAR(p[2], g.height, 1e-9) << seq;
    }
  }

  // A format GIS does not know: 400 naming it.
  const auto bad = http_get(port, "/api/v1/tracks?format=kml&" + query, viewer_token);
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_NE(bad.doc()["error"]["message"].get<std::string>().find("kml"), std::string::npos)
      << bad.body;

  // ogrinfo reads PostGIS directly: the geographic view in EPSG:4490, the grid view in the site's.
  const std::string pg = "PG:" + pg_keywords(site.options.url);
  const std::string where = "station = '" + site.station + "' AND seq <= " + std::to_string(last);
  {
    const auto info = ogrinfo(site.dir, {"-ro", "-so", "-where", where, pg, "fixes_geographic"});
    EXPECT_EQ(summary_value(info, "Feature Count"), std::to_string(grid.size())) << info;
    EXPECT_EQ(summary_value(info, "Geometry"), "3D Point") << info;
    EXPECT_NE(info.find("China Geodetic Coordinate System 2000"), std::string::npos) << info;
    EXPECT_NE(info.find("ID[\"EPSG\",4490]"), std::string::npos) << info;
    const auto points =
        ogr_points(ogrinfo(site.dir, {"-ro", "-q", "-where", where, pg, "fixes_geographic"}));
    std::map<std::int64_t, geodetic_fix> read;
    for (const auto& [seq, p] : points) read[seq] = {p[1], p[0], p[2]};
    expect_oracle(stored_grid, read, "PostGIS fixes_geographic via ogrinfo");
  }
  {
    const auto info = ogrinfo(site.dir, {"-ro", "-so", "-where", where, pg, "fixes_grid"});
    EXPECT_EQ(summary_value(info, "Feature Count"), std::to_string(grid.size())) << info;
    EXPECT_EQ(summary_value(info, "Geometry"), "3D Point") << info;
    EXPECT_NE(info.find("ID[\"EPSG\",4548]"), std::string::npos) << info;
    const auto points =
        ogr_points(ogrinfo(site.dir, {"-ro", "-q", "-where", where, pg, "fixes_grid"}));
    ASSERT_EQ(points.size(), grid.size());
    for (const auto& [seq, g] : stored_grid) {
      EXPECT_NEAR(points.at(seq)[0], g.easting, 1e-8) << seq;
      EXPECT_NEAR(points.at(seq)[1], g.northing, 1e-8) << seq;
    }
  }
  // gyrorts report: the track's first and last fix, in the stream's form, from PostgreSQL.
  {
    const auto out = site.dir / "report.json";
    test::child_process report({{GYRORTS_E2E_SERVE_BIN, "report", "--db", site.options.url,
                                 "--target", site.target, "--format", "json", "--passes"},
                                {},
                                test::output::file(out),
                                test::output::inherit()});
    const auto status = report.wait(std::chrono::seconds(60));
    ASSERT_TRUE(status && *status == 0) << "gyrorts report failed";
    const auto doc = nlohmann::json::parse(test::read_file(out));
    std::map<std::int64_t, grid_fix> ends_grid;
    std::map<std::int64_t, geodetic_fix> ends;
    for (const char* key : {"first_fix", "last_fix"}) {
      ASSERT_TRUE(doc.contains(key)) << doc.dump();
      const auto& f = doc[key];
      const auto seq = f["seq"].get<std::int64_t>();
      ends_grid[seq] = {f["northing"], f["easting"], f["height"]};
      ends[seq] = {f["latitude"], f["longitude"], f["ellipsoidal_height"]};
    }
    expect_oracle(ends_grid, ends, "gyrorts report");
  }
  EXPECT_EQ(site.serve->stop(), 0);
}

}  // namespace
}  // namespace gyrorts::e2e

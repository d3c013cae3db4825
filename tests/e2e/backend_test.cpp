// backend_test.cpp: the real backend (app/service_backend.cpp) over a running `gyrorts serve` with
// gyrorts-sim and PostgreSQL: REST, auth, commands, set-ups, events, tracks, analysis, replay.
#include "tests/e2e/e2e_harness.hpp"

#include <pqxx/pqxx>

#include <cmath>
#include <map>
#include <set>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

std::string command_body(const std::string& command) {
  return json{{"command", command}}.dump();
}

TEST(E2EBackend, HealthStationsAndCommands) {
  single_site site;
  const auto port = site.serve->port;
  ASSERT_TRUE(site.flowing(20, seconds(120))) << "never started tracking";

  const auto health = http_get(port, "/api/v1/health");
  ASSERT_EQ(health.status, 200) << health.body;
  EXPECT_EQ(health.doc()["database"]["up"], true) << health.body;
  ASSERT_EQ(health.doc()["stations"].size(), 1u);
  EXPECT_EQ(health.doc()["stations"][0]["id"], site.station);

  EXPECT_EQ(http_get(port, "/api/v1/stations").status, 401);
  const auto list = http_get(port, "/api/v1/stations", viewer_token);
  ASSERT_EQ(list.status, 200);
  EXPECT_EQ(list.doc()["stations"][0]["id"], site.station);

  const auto one = http_get(port, "/api/v1/stations/" + site.station, viewer_token);
  ASSERT_EQ(one.status, 200) << one.body;
  const auto s = one.doc();
  EXPECT_EQ(s["state"], "tracking");
  EXPECT_EQ(s["target"], site.target);
  // The set-up against the simulator's true station mark, with its sigmas.
  const auto truth = site.sim.truth();
  ASSERT_TRUE(s["setup"].is_object()) << one.body;
  EXPECT_NEAR(s["setup"]["northing"].get<double>(), truth["station"]["northing"].get<double>(),
              0.01);
  EXPECT_NEAR(s["setup"]["easting"].get<double>(), truth["station"]["easting"].get<double>(), 0.01);
  EXPECT_NEAR(s["setup"]["height"].get<double>(), truth["station"]["height"].get<double>(), 0.01);
  EXPECT_GT(s["setup"]["sigma"]["northing"].get<double>(), 0.0);
  EXPECT_GT(s["setup"]["sigma"]["omega_arcsec"].get<double>(), 0.0);
  // The last fix is one the stream delivered; the instrument is the simulator's identity.
  ASSERT_TRUE(s["last_fix"].is_object());
  std::set<std::int64_t> streamed;
  for (const auto seq : seqs_of(site.fixes())) streamed.insert(seq);
  EXPECT_EQ(s["last_fix"]["setup"], s["setup"]["id"]);
  EXPECT_TRUE(site.ws->wait_for(
      [&](const auto& m) {
        for (const auto& f : fixes_of(m, site.station))
          if (f["seq"] == s["last_fix"]["seq"]) return f == s["last_fix"];
        return false;
      },
      seconds(5)))
      << "last_fix not on the stream as such: " << s["last_fix"].dump();
  const auto scene =
      read_json_file(std::filesystem::path(GYRORTS_SOURCE_DIR) / "config/scenes/demo-face.json");
  EXPECT_EQ(s["instrument"]["name"], scene["instrument"]["name"]);
  const auto& serial = s["instrument"]["serial"];
  EXPECT_EQ(serial.is_string() ? serial.get<std::string>() : serial.dump(),
            scene["instrument"]["serial"].dump());
  EXPECT_EQ(http_get(port, "/api/v1/stations/no-such-station", viewer_token).status, 404);

  // Commands: 401 without a token, 403 for a viewer, 200 with the new state, 409 naming it.
  const auto cmd = "/api/v1/stations/" + site.station + "/commands";
  EXPECT_EQ(http_post(port, cmd, command_body("manual")).status, 401);
  EXPECT_EQ(http_post(port, cmd, command_body("manual"), viewer_token).status, 403);
  const auto manual = http_post(port, cmd, command_body("manual"), operator_token);
  ASSERT_EQ(manual.status, 200) << manual.body;
  EXPECT_EQ(manual.doc()["station"], site.station);
  const auto stop = http_post(port, cmd, command_body("stop"), operator_token);
  ASSERT_EQ(stop.status, 200) << stop.body;
  const std::string stopped = stop.doc()["state"];
  EXPECT_NE(stopped, "tracking");
  EXPECT_EQ(http_get(port, "/api/v1/stations/" + site.station, viewer_token).doc()["state"],
            stopped);
  const auto refused = http_post(port, cmd, command_body("accept"), operator_token);
  EXPECT_EQ(refused.status, 409) << refused.body;
  EXPECT_EQ(refused.error_code(), "invalid_in_state");
  EXPECT_NE(refused.doc()["error"]["message"].get<std::string>().find(stopped), std::string::npos)
      << refused.body;
  // Tracking again on the operator's instruction: fixes flow.
  const auto track =
      http_post(port, cmd, json{{"command", "search_target"}, {"target", site.target}}.dump(),
                operator_token);
  ASSERT_EQ(track.status, 200) << track.body;
  ASSERT_EQ(http_post(port, cmd, command_body("auto"), operator_token).status, 200);
  EXPECT_TRUE(site.flowing(20, seconds(60))) << "no fixes after search_target";
  // The commands are events in PostgreSQL with the role that gave them.
  const auto events =
      http_get(port, "/api/v1/stations/" + site.station + "/events?limit=10000", viewer_token);
  ASSERT_EQ(events.status, 200);
  int operator_commands = 0;
  const auto event_list = events.doc()["events"];
  for (const auto& e : event_list)
    if (e.value("kind", "") == "command" && e.value("role", "") == "operator") ++operator_commands;
  EXPECT_GE(operator_commands, 4) << events.body;
  EXPECT_EQ(site.serve->stop(), 0);
}

TEST(E2EBackend, SetupsEventsTracksAndAnalysisFromPostgres) {
  site_options o;
  o.static_target = true;
  single_site site(o);
  const auto port = site.serve->port;
  ASSERT_TRUE(site.flowing(100, seconds(150))) << "never tracked 100 fixes";
  // Stop tracking so that the stream, the store and the queries below see the same fixes.
  const auto cmd = "/api/v1/stations/" + site.station + "/commands";
  ASSERT_EQ(http_post(port, cmd, command_body("manual"), operator_token).status, 200);
  ASSERT_EQ(http_post(port, cmd, command_body("stop"), operator_token).status, 200);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto streamed = site.fixes();
  const auto last = streamed.back()["seq"].get<std::int64_t>();
  ASSERT_TRUE(stored_up_to(site.options.url, site.station, last, seconds(20)));

  // Set-ups: from PostgreSQL, the one the fixes refer to, at the true station.
  const auto setups = http_get(port, "/api/v1/setups?station=" + site.station, viewer_token);
  ASSERT_EQ(setups.status, 200) << setups.body;
  const auto list = setups.doc()["setups"];
  ASSERT_EQ(list.size(),
            static_cast<std::size_t>(db_count(
                site.options.url, "SELECT count(*) FROM setups WHERE station = $1", site.station)));
  ASSERT_FALSE(list.empty());
  EXPECT_EQ(list.back()["id"], streamed.back()["setup"]);
  const auto truth = site.sim.truth();
  EXPECT_NEAR(list.back()["northing"].get<double>(), truth["station"]["northing"].get<double>(),
              0.01);
  EXPECT_NEAR(list.back()["easting"].get<double>(), truth["station"]["easting"].get<double>(),
              0.01);
  EXPECT_EQ(http_get(port, "/api/v1/setups?station=nope", viewer_token).status, 404);

  // Events: every state the stream announced is stored, in order, newest last.
  const auto events =
      http_get(port, "/api/v1/stations/" + site.station + "/events?limit=10000", viewer_token);
  ASSERT_EQ(events.status, 200);
  // Every event (state changes, commands, faults) is a state message on the stream and a row.
  // The stream opens once the service answers, and the station may have connected to its
  // instrument just before: the stored events end with exactly the ones the stream saw, and only
  // the first few (the link coming up, the first level) may precede it.
  std::vector<std::pair<std::string, std::string>> stored, stream_states;
  const auto event_list = events.doc()["events"];
  for (const auto& e : event_list) stored.emplace_back(e["state"], e["reason"]);
  for (const auto& m : site.ws->messages())
    if (m.value("type", "") == "state") stream_states.emplace_back(m["state"], m["reason"]);
  ASSERT_FALSE(stream_states.empty());
  ASSERT_GE(stored.size(), stream_states.size()) << events.body;
  const auto before_stream = stored.size() - stream_states.size();
  EXPECT_LE(before_stream, 3u) << "events stored before the stream opened:\n" << events.body;
  const decltype(stored) seen_part(stored.begin() + static_cast<std::ptrdiff_t>(before_stream),
                                   stored.end());
  EXPECT_EQ(seen_part, stream_states) << events.body;
  EXPECT_EQ(stream_states.back().first, "set_up");  // after the stop above

  // Tracks: oldest first, each fix exactly as the stream sent it.
  const auto tracks = http_get(
      port, "/api/v1/tracks?target=" + site.target + "&station=" + site.station + "&limit=100000",
      viewer_token);
  ASSERT_EQ(tracks.status, 200);
  const auto fixes = tracks.doc()["fixes"];
  ASSERT_EQ(fixes.size(), streamed.size());
  std::map<std::int64_t, json> by_seq;
  for (const auto& f : streamed) by_seq[f["seq"].get<std::int64_t>()] = f;
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    if (i > 0) {
      ASSERT_GT(iso_to_us(fixes[i]["t"]), iso_to_us(fixes[i - 1]["t"]));
    }
    const auto it = by_seq.find(fixes[i]["seq"].get<std::int64_t>());
    ASSERT_NE(it, by_seq.end()) << fixes[i].dump();
    EXPECT_EQ(fixes[i], it->second) << "seq " << it->first;
  }
  // Grid GeoJSON: [easting, northing, height] of the same fixes, in the configured CRS.
  const auto geo = http_get(port,
                            "/api/v1/tracks?format=geojson-grid&target=" + site.target +
                                "&station=" + site.station + "&limit=100000",
                            viewer_token);
  ASSERT_EQ(geo.status, 200);
  const auto g = geo.doc();
  EXPECT_EQ(g["type"], "FeatureCollection");
  EXPECT_EQ(g["crs"]["properties"]["name"], site.config["site"]["crs"]);
  ASSERT_EQ(g["features"].size(), fixes.size());
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const auto& c = g["features"][i]["geometry"]["coordinates"];
    EXPECT_EQ(g["features"][i]["properties"]["seq"], fixes[i]["seq"]);
    EXPECT_DOUBLE_EQ(c[0].get<double>(), fixes[i]["easting"].get<double>());
    EXPECT_DOUBLE_EQ(c[1].get<double>(), fixes[i]["northing"].get<double>());
    EXPECT_DOUBLE_EQ(c[2].get<double>(), fixes[i]["height"].get<double>());
  }

  // Analysis against the simulator's truth (the prism stands still): n and RMSE as computed here.
  json mark;
  for (const auto& t : truth["targets"]) mark = t;
  char query[256];
  std::snprintf(query, sizeof query, "&truth_northing=%.4f&truth_easting=%.4f&truth_height=%.4f",
                mark["northing"].get<double>(), mark["easting"].get<double>(),
                mark["height"].get<double>());
  const auto analysis =
      http_get(port, "/api/v1/analysis?target=" + site.target + query, viewer_token);
  ASSERT_EQ(analysis.status, 200) << analysis.body;
  const auto a = analysis.doc();
  const auto all =
      http_get(port, "/api/v1/tracks?target=" + site.target + "&limit=100000", viewer_token)
          .doc()["fixes"];
  double sn = 0, se = 0, sh = 0;
  for (const auto& f : all) {
    sn += std::pow(
        f["northing"].get<double>() - std::round(mark["northing"].get<double>() * 1e4) / 1e4, 2);
    se += std::pow(
        f["easting"].get<double>() - std::round(mark["easting"].get<double>() * 1e4) / 1e4, 2);
    sh += std::pow(f["height"].get<double>() - std::round(mark["height"].get<double>() * 1e4) / 1e4,
                   2);
  }
  const auto n = static_cast<double>(all.size());
  ASSERT_EQ(a["n"].get<std::size_t>(), all.size());
  ASSERT_EQ(all.size(), fixes.size());
  EXPECT_NEAR(a["rmse_north"].get<double>(), std::sqrt(sn / n), 1e-9);
  EXPECT_NEAR(a["rmse_east"].get<double>(), std::sqrt(se / n), 1e-9);
  EXPECT_NEAR(a["rmse_height"].get<double>(), std::sqrt(sh / n), 1e-9);
  // 4" of gyro constant error and 15" of run scatter at about 40 m: centimetres at most.
  EXPECT_LT(a["rmse_3d"].get<double>(), 0.03) << analysis.body;

  // The same fixes stored an hour earlier under a station the configuration does not know (a
  // station since removed from the file, say): the first fix of the target is that station's, it
  // has no control point to refer the error to, so 422 naming the station.
  {
    pqxx::connection c(site.options.url);
    pqxx::work tx(c);
    tx.exec_params(
        "INSERT INTO fixes (station, seq, target, setup_id, measured_at, received_at, hz, v, "
        "slope, "
        "northing, easting, height, covariance, velocity, smoothed_northing, smoothed_easting, "
        "smoothed_height, quality, geom) SELECT 'ghost-station', seq, target, setup_id, "
        "measured_at - interval '1 hour', received_at - interval '1 hour', hz, v, slope, northing, "
        "easting, height, covariance, velocity, "
        "smoothed_northing, smoothed_easting, smoothed_height, quality, geom FROM fixes WHERE "
        "station = $1",
        site.station);
    tx.commit();
  }
  const auto ghost = http_get(port, "/api/v1/analysis?target=" + site.target + query, viewer_token);
  EXPECT_EQ(ghost.status, 422) << ghost.body;
  EXPECT_NE(ghost.body.find("ghost-station"), std::string::npos) << ghost.body;
  EXPECT_NE(ghost.body.find("control point"), std::string::npos) << ghost.body;
  {
    pqxx::connection c(site.options.url);
    pqxx::work tx(c);
    tx.exec("DELETE FROM fixes WHERE station = 'ghost-station'");
    tx.commit();
  }
  EXPECT_EQ(site.serve->stop(), 0);
}

}  // namespace
}  // namespace gyrorts::e2e

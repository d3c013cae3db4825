// stations_test.cpp: scenes of several stations: the reader (stations[] and station, errors naming
// the key), the one truth they share (the same prism seen by both, an occluder that hides it from
// one only, advances of one station), the control routes per station and the ports per station.
#include "drivers/geocom/rpc.hpp"
#include "drivers/sim/cli.hpp"
#include "drivers/sim/control_routes.hpp"
#include "drivers/sim/scene.hpp"
#include "drivers/sim/scene_error.hpp"
#include "drivers/sim/simulator.hpp"
#include "drivers/sim/truth.hpp"
#include "sim_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <variant>
#include <vector>

namespace gyrorts::sim {
namespace {

namespace rpc = geocom::rpc;
using test::at;
using test::req;

std::pair<std::string, std::string> error_of(const nlohmann::json& document) {
  try {
    (void)parse_scene(document);
  } catch (const scene_error& e) {
    return {e.key(), e.what()};
  }
  return {"(no error)", ""};
}

nlohmann::json body_of(const control_answer& a) {
  return nlohmann::json::parse(a.body);
}

// The horizontal distance from point p to the segment a-b, written out here (not the simulator's).
double off_line(double pn, double pe, double an, double ae, double bn, double be) {
  const double dn = bn - an, de = be - ae;
  double f = ((pn - an) * dn + (pe - ae) * de) / (dn * dn + de * de);
  f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
  return std::hypot(pn - (an + f * dn), pe - (ae + f * de));
}

TEST(SceneStations, StationsListAndTheSingleStationAreOneModel) {
  const auto one = test::base();
  ASSERT_EQ(one.stations.size(), 1u);
  EXPECT_EQ(one.stations[0].station.id, "st-1");
  EXPECT_EQ(one.stations[0].identity.serial, one.identity.serial);
  EXPECT_EQ(stations_of(one).size(), 1u);

  auto doc = test::two_station_scene();
  doc["instrument"] = {{"serial", 4000100}, {"name", "TS60G"}, {"profile", "ts"}};
  doc["stations"][1]["instrument"] = {{"internal_temperature_c", 30.0}};
  const auto two = parse_scene(doc);
  ASSERT_EQ(two.stations.size(), 2u);
  EXPECT_EQ(two.station.id, "st-1");  // the first station is the scene's `station`
  EXPECT_EQ(two.identity.serial, 4000100);
  const auto& second = two.stations[1];
  EXPECT_EQ(second.station.id, "st-2");
  EXPECT_DOUBLE_EQ(second.station.instrument_height, 0.3);
  EXPECT_NEAR(second.station.advance.distance, 0.6, 1e-12);
  // The second instrument inherits the scene's block, with a serial of its own and its override.
  EXPECT_EQ(second.identity.serial, 4000101);
  EXPECT_EQ(second.identity.name, "TS60G");
  EXPECT_EQ(second.identity.profile, instrument_profile::ts);
  EXPECT_EQ(second.identity.device_class, two.identity.device_class);
  EXPECT_DOUBLE_EQ(second.identity.internal_temperature, 30.0);
  EXPECT_DOUBLE_EQ(two.stations[0].identity.internal_temperature, 24.5);

  const auto view = station_view(two, 1);
  EXPECT_EQ(view.station.id, "st-2");
  EXPECT_EQ(view.identity.serial, 4000101);
  EXPECT_EQ(view.targets.size(), two.targets.size());
  EXPECT_EQ(station_seed(7, 0), 7u);
  EXPECT_NE(station_seed(7, 1), station_seed(7, 0));
}

TEST(SceneStations, ErrorsNameTheKey) {
  const auto two = test::two_station_scene();
  {
    auto doc = two;
    doc["stations"][1]["id"] = "st-1";
    const auto [key, what] = error_of(doc);
    EXPECT_EQ(key, "/stations/1/id");
    EXPECT_NE(what.find("duplicate"), std::string::npos) << what;
  }
  {
    auto doc = two;
    doc["station"] = doc["stations"][0];
    EXPECT_EQ(error_of(doc).first, "/stations");
  }
  {
    auto doc = two;
    doc["stations"] = nlohmann::json::array();
    EXPECT_EQ(error_of(doc).first, "/stations");
  }
  {
    auto doc = two;
    doc["stations"][0].erase("id");
    EXPECT_EQ(error_of(doc).first, "/stations/0/id");
  }
  {
    auto doc = two;
    doc["stations"][1]["heigth"] = 1.0;
    EXPECT_EQ(error_of(doc).first, "/stations/1/heigth");
  }
  {
    auto doc = two;
    doc["stations"][1]["advance"]["distance_m"] = "far";
    EXPECT_EQ(error_of(doc).first, "/stations/1/advance/distance_m");
  }
  {
    auto doc = two;
    doc["stations"][1]["instrument"] = {{"serial", "x"}};
    EXPECT_EQ(error_of(doc).first, "/stations/1/instrument/serial");
  }
  {
    // The scene's serial is the first station's; a second given the same one is refused.
    auto doc = two;
    doc["stations"][1]["instrument"] = {{"serial", 1000001}};
    const auto [key, what] = error_of(doc);
    EXPECT_EQ(key, "/stations/1/instrument/serial");
    EXPECT_NE(what.find("1000001"), std::string::npos) << what;
  }
  {
    auto doc = two;
    doc["occlusions"][1]["moves_with_face"] = true;
    doc["occlusions"][1]["advances_with"] = "st-3";
    const auto [key, what] = error_of(doc);
    EXPECT_EQ(key, "/occlusions/1/advances_with");
    EXPECT_NE(what.find("st-1, st-2"), std::string::npos) << what;
  }
  {
    auto doc = two;
    doc["occlusions"][1]["advances_with"] = "st-2";  // without moves_with_face
    EXPECT_EQ(error_of(doc).first, "/occlusions/1/advances_with");
  }
  {
    auto doc = two;
    doc["targets"][2]["advances_with"] = "nowhere";
    EXPECT_EQ(error_of(doc).first, "/targets/2/advances_with");
  }
  {
    // The single block keeps its keys.
    auto doc = test::base_scene();
    doc["station"].erase("northing");
    EXPECT_EQ(error_of(doc).first, "/station/northing");
  }
}

TEST(SceneStations, ShippedTwoStationFace) {
  const auto s = load_scene(test::shipped_scene("face-300m-two-stations.json"));
  ASSERT_EQ(s.stations.size(), 2u);
  EXPECT_EQ(s.stations[0].station.id, "face-1");
  EXPECT_EQ(s.stations[1].station.id, "face-2");
  EXPECT_EQ(s.stations[0].identity.serial, 3004711);
  EXPECT_EQ(s.stations[1].identity.serial, 3004802);
  EXPECT_EQ(s.control_points.size(), 4u);
  EXPECT_EQ(s.occlusions.size(), 4u);
  ASSERT_EQ(s.targets.size(), 1u);
  const auto& path = *s.targets[0].path;
  EXPECT_DOUBLE_EQ(path.speed, 0.25);
  const auto& p = path.points;
  double length = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    length += std::hypot(p[i].northing - p[i - 1].northing, p[i].easting - p[i - 1].easting);
  }
  EXPECT_NEAR(length, 300.0, 0.01);
  // Each station 15 m from its end of the face, 3.5 m behind the shearer's line.
  const auto along_and_behind = [&](const geo::grid_point& q) {
    const double dn = q.northing - p.front().northing, de = q.easting - p.front().easting;
    const double az = geo::deg_to_rad(30.0);
    return std::pair{dn * std::cos(az) + de * std::sin(az),
                     -(dn * std::cos(az + geo::pi / 2) + de * std::sin(az + geo::pi / 2))};
  };
  const auto [u1, w1] = along_and_behind(s.stations[0].station.position);
  const auto [u2, w2] = along_and_behind(s.stations[1].station.position);
  EXPECT_NEAR(u1, 15.0, 1e-3);
  EXPECT_NEAR(u2, 285.0, 1e-3);
  EXPECT_NEAR(w1, 3.5, 1e-3);
  EXPECT_NEAR(w2, 3.5, 1e-3);
}

// The shearer's positions along the face (u from the tailgate end) where a station loses it, found
// by hand from the geometry (horizontal lines of sight past the legs' circles), against the
// simulator's truth, and the stretches the scene's description gives: each station loses it only
// where the other sees it.
TEST(SceneStations, ShippedFaceLegsHideTheShearerFromOneStationAtATime) {
  const auto s = load_scene(test::shipped_scene("face-300m-two-stations.json"));
  const truth_model truth(s);
  const auto& a = s.targets[0].path->points.front();
  const auto& b = s.targets[0].path->points.back();
  const double length = std::hypot(b.northing - a.northing, b.easting - a.easting);
  std::vector<std::vector<std::pair<double, double>>> hidden(2);
  for (double u = 0.0; u <= 300.0; u += 0.01) {
    const double f = u / length;
    geo::grid_point shearer{a.northing + f * (b.northing - a.northing),
                            a.easting + f * (b.easting - a.easting), -468.0};
    bool any_hidden = false;
    for (std::size_t k = 0; k < 2; ++k) {
      const auto& st = s.stations[k].station.position;
      bool by_hand = false;
      for (const auto& leg : s.occlusions) {
        by_hand = by_hand || off_line(leg.northing, leg.easting, st.northing, st.easting,
                                      shearer.northing, shearer.easting) < leg.radius;
      }
      ASSERT_EQ(truth.occluded(st, shearer, at(0)), by_hand) << "station " << k << ", u " << u;
      if (!by_hand) continue;
      ASSERT_FALSE(any_hidden) << "hidden from both stations at u " << u;
      any_hidden = true;
      auto& runs = hidden[k];
      if (runs.empty() || u - runs.back().second > 0.015) {
        runs.emplace_back(u, u);
      } else {
        runs.back().second = u;
      }
    }
  }
  // The description's stretches, to the 0.1 m it gives them.
  const std::vector<std::vector<std::pair<double, double>>> expected = {
      {{58.1, 66.6}, {121.2, 131.3}}, {{168.7, 178.8}, {233.4, 241.9}}};
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(hidden[k].size(), expected[k].size()) << "station " << k;
    for (std::size_t i = 0; i < hidden[k].size(); ++i) {
      EXPECT_NEAR(hidden[k][i].first, expected[k][i].first, 0.06) << k << " " << i;
      EXPECT_NEAR(hidden[k][i].second, expected[k][i].second, 0.06) << k << " " << i;
    }
  }
}

TEST(TruthStations, OneTruthForBothStations) {
  const auto s = parse_scene(test::two_station_scene());
  simulator sim(test::two_station_scene(), 3, "");
  ASSERT_EQ(sim.station_count(), 2u);
  EXPECT_EQ(&sim.engine(0).truth(), &sim.engine(1).truth());
  EXPECT_EQ(&sim.engine(1).truth(), &sim.truth());
  EXPECT_EQ(sim.engine(1).station_index(), 1u);
  EXPECT_EQ(sim.engine(1).station_id(), "st-2");
  const auto& truth = sim.truth();
  EXPECT_EQ(truth.station_count(), 2u);
  EXPECT_EQ(truth.find_station("st-2"), 1u);
  const auto& st2 = truth.station_at(1, at(1));
  EXPECT_EQ(st2.position.easting, 482860.0);
  EXPECT_NEAR(st2.orientation, geo::deg_to_rad(250.0), 1e-12);
  EXPECT_EQ(sim.engine(1).station_truth(at(1)).position.easting, 482860.0);
  EXPECT_EQ(truth.station_at(0, at(1)).position.easting, 482800.0);

  // The occluders, by hand: "leg" lies on no line from st-2 to T2 and "leg-2" halfway along it.
  const auto t2 = *truth.find("T2");
  const auto p = truth.prism_at(t2, at(1));
  const auto& st1 = truth.station_at(0, at(1)).position;
  const auto& leg2 = s.occlusions[1];
  EXPECT_LT(off_line(leg2.northing, leg2.easting, st2.position.northing, st2.position.easting,
                     p.northing, p.easting),
            1e-3);
  EXPECT_GT(off_line(leg2.northing, leg2.easting, st1.northing, st1.easting, p.northing, p.easting),
            25.0);
  EXPECT_TRUE(truth.occluded(st2.position, p, at(1)));
  EXPECT_FALSE(truth.occluded(st1, p, at(1)));
  // The mover (on E = st-1 + 30, N = 0...30) hides behind "leg" (+15, +15) from st-1 near its far
  // end, never from st-2 (+0, +60): the nearest point to the leg of any line from st-2 to the mover
  // is the mover itself, 15 m east of the leg or more; leg-2 (N +34.3) lies north of every such
  // line.
  const auto mover = *truth.find("mover");
  bool hidden_from_first = false;
  for (double t = 0.0; t < 64.0; t += 0.05) {
    const auto q = truth.prism_at(mover, at(t));
    hidden_from_first = hidden_from_first || truth.occluded(st1, q, at(t));
    ASSERT_FALSE(truth.occluded(st2.position, q, at(t))) << t;
  }
  EXPECT_TRUE(hidden_from_first);

  // The instruments: ATR finds T2 from st-1 and nothing from st-2; both find T1.
  for (std::size_t k = 0; k < 2; ++k) {
    auto& e = sim.engine(k);
    ASSERT_EQ(e.handle(req(rpc::lev_start_levelling), at(0)).reply.rc, 0);
    const auto view = station_view(s, k);
    const auto& st = truth.station_at(k, at(1));
    for (const char* id : {"T1", "T2"}) {
      const auto i = *truth.find(id);
      const auto x = test::expect_sight(view, st.position, st.orientation, truth.mark_at(i, at(1)),
                                        truth.prisms()[i].params.reflector_height);
      const int rc = e.handle(req(rpc::aut_make_positioning, x.hz, x.v, std::int64_t{0},
                                  std::int64_t{1}, false),
                              at(1))
                         .reply.rc;
      const bool hidden = k == 1 && std::string(id) == "T2";
      EXPECT_EQ(rc, hidden ? 8710 : 0) << "station " << k << " to " << id;
    }
  }
}

TEST(TruthStations, AnAdvanceMovesItsStationAndWhatAdvancesWithIt) {
  auto doc = test::two_station_scene();
  doc["occlusions"][1]["moves_with_face"] = true;
  doc["occlusions"][1]["advances_with"] = "st-2";
  const auto s = parse_scene(doc);
  truth_model truth(s);
  const auto mover = *truth.find("mover");  // moves with the face: with st-1, the first
  const auto before = truth.mark_at(mover, at(10));
  truth.advance(1, at(5), 0.6, 0.0, 0.0);
  const double az = geo::deg_to_rad(120.0);
  EXPECT_NEAR(truth.station_at(1, at(6)).position.northing, 4374000.0 + 0.6 * std::cos(az), 1e-9);
  EXPECT_EQ(truth.station_at(0, at(6)).position.northing, 4374000.0);
  EXPECT_EQ(truth.mark_at(mover, at(10)).northing, before.northing);
  EXPECT_EQ(truth.station_history(0).size(), 1u);
  EXPECT_EQ(truth.station_history(1).size(), 2u);
  // leg-2 moved with st-2: the line from st-2's new place to T2 moved by the advance (0.6 m at
  // azimuth 120 deg) passes through it; had the leg stayed, that line would pass 0.6 sin(135.3 deg)
  // = 0.42 m from it, beyond its 0.2 m.
  auto shifted = truth.prism_at(*truth.find("T2"), at(6));
  shifted.northing += 0.6 * std::cos(az);
  shifted.easting += 0.6 * std::sin(az);
  EXPECT_TRUE(truth.occluded(truth.station_at(1, at(6)).position, shifted, at(6)));
  const auto json = truth.to_json(at(6), utc_time{});
  ASSERT_EQ(json["stations"].size(), 2u);
  EXPECT_EQ(json["stations"][1]["id"], "st-2");
  EXPECT_NEAR(json["stations"][1]["northing"].get<double>(), 4374000.0 + 0.6 * std::cos(az), 1e-9);
  EXPECT_EQ(json["station"], json["stations"][0]);
  truth.advance(0, at(7), 0.8, 0.0, 0.0);
  EXPECT_NEAR(truth.mark_at(mover, at(10)).northing - before.northing, 0.8 * std::cos(az), 1e-9);
}

TEST(ControlStations, AdvanceAndFaultsNameTheirStation) {
  simulator sim(test::two_station_scene(), 1, "");
  // Several stations: which one must be said.
  auto a = route_control(sim, "POST", "/station/advance", "{}");
  EXPECT_EQ(a.status, 400);
  EXPECT_EQ(body_of(a)["key"], "/station");
  a = route_control(sim, "POST", "/station/advance", R"({"station": "st-9"})");
  EXPECT_EQ(a.status, 400);
  EXPECT_EQ(body_of(a)["key"], "/station");
  a = route_control(sim, "POST", "/station/advance", R"({"station": "st-2", "distance_m": 1})");
  ASSERT_EQ(a.status, 200) << a.body;
  EXPECT_EQ(body_of(a)["station"]["id"], "st-2");
  const auto truth = body_of(route_control(sim, "GET", "/truth", ""));
  ASSERT_EQ(truth["stations"].size(), 2u);
  const double az = geo::deg_to_rad(120.0);
  EXPECT_NEAR(truth["stations"][1]["northing"].get<double>(), 4374000.0 + std::cos(az), 1e-9);
  EXPECT_EQ(truth["stations"][0]["northing"], 4374000.0);
  EXPECT_EQ(truth["station"]["id"], "st-1");

  for (const char* path : {"/fault/drop", "/fault/garbage", "/fault/reboot"}) {
    EXPECT_EQ(route_control(sim, "POST", path, "{}").status, 400) << path;
  }
  EXPECT_EQ(route_control(sim, "POST", "/fault/stall", R"({"seconds": 5})").status, 400);
  ASSERT_EQ(
      route_control(sim, "POST", "/fault/stall", R"({"station": "st-2", "seconds": 5})").status,
      200);
  EXPECT_GT(sim.faults(1).stall_until, sim.now());
  EXPECT_LT(sim.faults(0).stall_until, sim.now());
  ASSERT_EQ(route_control(sim, "POST", "/fault/garbage", R"({"station": "st-1"})").status, 200);
  EXPECT_EQ(sim.faults(0).garbage.size(), 1u);
  EXPECT_TRUE(sim.faults(1).garbage.empty());
  bool dropped_second = false;
  sim.set_dropper(1, [&] { return dropped_second = true; });
  EXPECT_EQ(body_of(route_control(sim, "POST", "/fault/drop", R"({"station": "st-2"})"))["dropped"],
            true);
  EXPECT_TRUE(dropped_second);
  ASSERT_EQ(
      route_control(sim, "POST", "/fault/reboot", R"({"station": "st-2", "busy_s": 1000})").status,
      200);
  // st-1's next reply is the garbage queued for it, then it answers; only st-2 rebooted: busy.
  const std::string serial_request = "%R1Q,5003,1:";
  EXPECT_NE(sim.on_line(0, serial_request).bytes.find(":#!"), std::string::npos);
  EXPECT_EQ(sim.on_line(0, serial_request).bytes, "%R1P,0,1:0,1000001\r\n");
  EXPECT_EQ(sim.on_line(1, serial_request).bytes, "%R1P,0,1:1293\r\n");

  const auto status = body_of(route_control(sim, "GET", "/status", ""));
  ASSERT_EQ(status["stations"].size(), 2u);
  EXPECT_EQ(status["stations"][0]["id"], "st-1");
  EXPECT_EQ(status["stations"][1]["serial"], 1000002);
  EXPECT_EQ(status["stations"][1]["busy"], true);
  EXPECT_EQ(status["busy"], false);  // the top level is the first station's
  EXPECT_EQ(status["stations"][0]["requests"], 2);
}

TEST(ControlStations, EachStationAnswersAsItsOwnInstrument) {
  simulator sim(test::two_station_scene(), 1, "");
  EXPECT_EQ(sim.on_line(0, std::string("%R1Q,5003,4:")).bytes, "%R1P,0,4:0,1000001\r\n");
  EXPECT_EQ(sim.on_line(1, std::string("%R1Q,5003,4:")).bytes, "%R1P,0,4:0,1000002\r\n");
  EXPECT_EQ(sim.requests(0), 1u);
  EXPECT_EQ(sim.requests(1), 1u);
  EXPECT_EQ(sim.requests(), 2u);
}

TEST(CliStations, ListenRepeatedOrOnceForAll) {
  const auto parsed =
      parse_cli({"--scene", "s.json", "--listen", "127.0.0.1:7201", "--listen", "127.0.0.1:7203"});
  ASSERT_TRUE(std::holds_alternative<cli_options>(parsed));
  const auto& o = std::get<cli_options>(parsed);
  ASSERT_EQ(o.listens.size(), 2u);
  EXPECT_EQ(o.listen.port, 7201);
  EXPECT_EQ(o.listens[1].port, 7203);
  const auto replay =
      parse_cli({"--replay", "t.trace", "--listen", "127.0.0.1:1", "--listen", "127.0.0.1:2"});
  ASSERT_TRUE(std::holds_alternative<cli_error>(replay));

  const std::vector<std::string> ids = {"face-1", "face-2"};
  const auto ports_of = [&](const std::vector<host_port>& listens) {
    std::vector<std::uint16_t> out;
    const auto r = station_listens(listens, ids);
    if (const auto* e = std::get_if<cli_error>(&r)) {
      ADD_FAILURE() << e->message;
      return out;
    }
    for (const auto& hp : std::get<std::vector<host_port>>(r)) out.push_back(hp.port);
    return out;
  };
  EXPECT_EQ(ports_of({{"127.0.0.1", 0}}), (std::vector<std::uint16_t>{0, 0}));
  EXPECT_EQ(ports_of({{"127.0.0.1", 7201}}), (std::vector<std::uint16_t>{7201, 7202}));
  EXPECT_EQ(ports_of({{"127.0.0.1", 7201}, {"127.0.0.1", 7301}}),
            (std::vector<std::uint16_t>{7201, 7301}));
  const auto three = station_listens({{"127.0.0.1", 1}, {"127.0.0.1", 2}, {"127.0.0.1", 3}}, ids);
  ASSERT_TRUE(std::holds_alternative<cli_error>(three));
  EXPECT_NE(std::get<cli_error>(three).message.find("given 3 times for a scene of 2 stations"),
            std::string::npos)
      << std::get<cli_error>(three).message;
  const auto two_for_one = station_listens({{"127.0.0.1", 1}, {"127.0.0.1", 2}}, {"face-1"});
  ASSERT_TRUE(std::holds_alternative<cli_error>(two_for_one));
  EXPECT_TRUE(std::holds_alternative<cli_error>(station_listens({{"127.0.0.1", 65535}}, ids)));
}

}  // namespace
}  // namespace gyrorts::sim

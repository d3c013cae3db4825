// calibration_test.cpp: the gyro calibration workflow through `gyrorts serve`, gyrorts-sim and
// PostgreSQL on the demo face with a second roadway control point (a free station on two): five
// north seeks at a run sigma of 10" estimate the scene's true constant within 3 sigma of the mean;
// the calibration is listed by the API and the CLI; set-ups use it only once it is accepted, also
// after a restart, and a backsight set-up on it is oriented within what its sigmas allow. A link
// loss in the middle of a calibration stores nothing and the station recovers.
#include "tests/e2e/e2e_harness.hpp"

#include <cmath>

namespace gyrorts::e2e {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

constexpr double run_sigma_arcsec = 10.0;
constexpr double arcsec_per_rad = 180.0 * 3600.0 / 3.14159265358979323846;

// A second roadway control point 40 m outby of the station, beside CP-R1.
const json second_control_point = {
    {"id", "CP-R2"}, {"northing", 4374028.68}, {"easting", 482766.33}, {"height", -470.5}};

struct calibration_site {
  calibration_site() : station(unique_id("st")), target(unique_id("tg")) {
    scene = demo_scene(20);
    auto cp = second_control_point;
    cp["prism_constant"] = 0.0;
    cp["reflector_height"] = 0.0;
    scene["control_points"].push_back(cp);
    scene["gyro"]["run_sigma_arcsec"] = run_sigma_arcsec;
    scene["gyro"]["reported_sigma_arcsec"] = run_sigma_arcsec;
    sim = std::make_unique<sim_process>(dir, "sim", scene);
    config = demo_config(dir, {{station, sim->geocom_port}}, target, 20);
    auto c = second_control_point;
    c["sigma"] = config["control_points"][0]["sigma"];
    config["control_points"].push_back(c);
    auto& st = config["stations"][0];
    st["control_points"] = json::array({"CP-R1", "CP-R2"});
    st["setup_method"] = "free_station";
    // Every set-up runs the north seek (by default one after `moved` orients from the two control
    // points alone): the set-ups after `moved` below show the constant the gyro's ω used.
    st["resetup"] = {{"north_seek", "always"}};
    start();
  }
  ~calibration_site() {
    if (ws) dump_states(*ws);
    if (::testing::Test::HasFailure()) dir.keep();
  }
  void start() {
    ws.reset();
    serve = std::make_unique<serve_process>(dir, config);
    ws = std::make_unique<ws_stream>(serve->port, stream_target(station));
  }
  std::uint16_t port() const { return serve->port; }
  std::string base() const { return "/api/v1/stations/" + station; }
  json view() { return http_get(port(), base(), viewer_token).doc(); }
  bool in_state(const std::string& state, seconds timeout) {
    return eventually([&] { return view().value("state", "") == state; }, timeout,
                      milliseconds(200));
  }
  reply calibrate(const std::string& body, const char* token = operator_token) {
    return http_call(port(), "POST", base() + "/gyro_calibrations", token, body);
  }
  json calibrations() {
    return http_get(port(), base() + "/gyro_calibrations", viewer_token).doc()["gyro_calibrations"];
  }
  json setups() {
    return http_get(port(), "/api/v1/setups?station=" + station, viewer_token).doc()["setups"];
  }
  // Sends `moved` (the station sets up again) and returns the set-up that follows.
  json next_setup() {
    const auto before = setups().size();
    const auto r = http_call(port(), "POST", base() + "/commands", operator_token,
                             json{{"command", "moved"}}.dump());
    EXPECT_EQ(r.status, 200) << r.body;
    json out;
    eventually(
        [&] {
          const auto list = setups();
          if (list.size() <= before) return false;
          out = list.back();
          return true;
        },
        seconds(150), milliseconds(250));
    return out;
  }

  scratch_dir dir;
  std::string station, target;
  json scene;
  std::unique_ptr<sim_process> sim;
  json config;
  std::unique_ptr<serve_process> serve;
  std::unique_ptr<ws_stream> ws;
};

// `gyrorts gyro-calibrations` as a program: its stdout as JSON and its exit code.
std::pair<json, int> cli_list(const std::vector<std::string>& args) {
  child cli("gyrorts", GYRORTS_E2E_SERVE_BIN, args);
  std::string out;
  while (auto line = cli.read_line(seconds(30))) out += *line + "\n";
  const auto code = cli.wait(seconds(30)).value_or(-1);
  return {json::parse(out, nullptr, false), code};
}

double angle_arcsec(double a_rad, double b_rad) {
  return std::remainder(a_rad - b_rad, 2.0 * 3.14159265358979323846) * arcsec_per_rad;
}

TEST(E2ECalibration, FiveRunsEstimateTheTrueConstantWhichSetUpsUseOnlyOnceAccepted) {
  calibration_site site;
  const double true_constant = site.scene["gyro"]["true_constant_arcsec"].get<double>();
  const double configured = site.config["stations"][0]["gyro_constant_arcsec"].get<double>();
  ASSERT_TRUE(site.in_state("tracking", seconds(180))) << site.view().dump();

  // The request is checked before anything starts.
  EXPECT_EQ(site.calibrate(R"({"runs": "five"})").status, 400);
  EXPECT_EQ(site.calibrate(R"({})").status, 400);
  const auto one = site.calibrate(R"({"runs": 1})");
  EXPECT_EQ(one.status, 422) << one.body;
  EXPECT_NE(one.body.find("runs"), std::string::npos) << one.body;
  EXPECT_EQ(site.calibrate(R"({"runs": 51})").status, 422);
  EXPECT_EQ(site.calibrate(R"({"runs": 5})", viewer_token).status, 403);

  const auto started = site.calibrate(R"({"runs": 5})");
  ASSERT_EQ(started.status, 202) << started.body;
  EXPECT_EQ(started.doc()["state"], "calibrating_gyro");
  const auto during = site.view();
  EXPECT_EQ(during["state"], "calibrating_gyro");
  EXPECT_EQ(during["calibration"]["runs"], 5);
  EXPECT_EQ(during["calibration"]["by"], "e2e operator");
  // Not twice at once.
  const auto again = site.calibrate(R"({"runs": 5})");
  EXPECT_EQ(again.status, 409) << again.body;
  EXPECT_EQ(again.error_code(), "invalid_in_state");

  // Stored before it is done; then the station tracks again.
  json list;
  ASSERT_TRUE(eventually(
      [&] {
        list = site.calibrations();
        return list.size() == 1;
      },
      seconds(120), milliseconds(250)));
  ASSERT_TRUE(site.in_state("tracking", seconds(120))) << site.view().dump();
  const auto cal = list[0];
  const auto id = cal["id"].get<std::int64_t>();
  EXPECT_EQ(cal["runs"], 5);
  EXPECT_EQ(cal["run_values"].size(), 5u);
  EXPECT_EQ(cal["accepted"], false);
  EXPECT_EQ(cal["by"], "e2e operator");
  EXPECT_EQ(cal["station"], site.station);
  const auto serial = cal["instrument"]["serial"].get<std::string>();
  EXPECT_FALSE(serial.empty());
  const double delta = cal["gyro_constant_arcsec"].get<double>();
  const double sigma_mean = cal["sigma_mean_arcsec"].get<double>();
  // Within 3 sigma of the mean (10" / sqrt(5) = 4.47") of the truth; the sigma from the five
  // runs' scatter near it (chi-square with 4 degrees of freedom: 0.15 to 2.2 times, 99.8 %).
  const double nominal = run_sigma_arcsec / std::sqrt(5.0);
  EXPECT_LT(std::abs(delta - true_constant), 3.0 * nominal)
      << "constant " << delta << "\", true " << true_constant << "\"";
  EXPECT_GT(sigma_mean, 0.15 * nominal);
  EXPECT_LT(sigma_mean, 2.2 * nominal);
  std::printf("calibration %lld: %.2f\" +- %.2f\" (true %.2f\", configured %.2f\")\n",
              static_cast<long long>(id), delta, sigma_mean, true_constant, configured);

  // The CLI lists it.
  const auto [doc, code] = cli_list({"gyro-calibrations", "--db", db_url(), "--instrument", serial,
                                     "--site", site.config["site"]["id"]});
  EXPECT_EQ(code, 0);
  ASSERT_TRUE(doc.is_object()) << "not JSON";
  ASSERT_EQ(doc["gyro_calibrations"].size(), 1u) << doc.dump();
  EXPECT_EQ(doc["gyro_calibrations"][0]["id"], id);
  EXPECT_EQ(doc["gyro_calibrations"][0]["gyro_constant_arcsec"], cal["gyro_constant_arcsec"]);

  // Not accepted: the next set-up keeps the configured constant.
  const auto before = site.next_setup();
  ASSERT_TRUE(before.is_object()) << "no set-up after moved";
  EXPECT_EQ(before["gyro_constant_source"], "config") << before.dump();
  EXPECT_TRUE(before["gyro_calibration"].is_null());
  EXPECT_NEAR(before["gyro_constant_arcsec"].get<double>(), configured, 1e-6);

  // Accepted: from now on it is the instrument's constant.
  EXPECT_EQ(
      http_call(site.port(), "POST",
                site.base() + "/gyro_calibrations/" + std::to_string(id) + "/accept", viewer_token)
          .status,
      403);
  const auto accepted = http_call(
      site.port(), "POST", site.base() + "/gyro_calibrations/" + std::to_string(id) + "/accept",
      operator_token);
  ASSERT_EQ(accepted.status, 200) << accepted.body;
  EXPECT_EQ(accepted.doc()["accepted"], true);
  EXPECT_EQ(accepted.doc()["accepted_by"], "e2e operator");
  EXPECT_EQ(http_call(site.port(), "POST",
                      site.base() + "/gyro_calibrations/" + std::to_string(id) + "/accept",
                      operator_token)
                .status,
            409);
  EXPECT_EQ(http_call(site.port(), "POST", site.base() + "/gyro_calibrations/999999999/accept",
                      operator_token)
                .status,
            404);
  ASSERT_TRUE(site.in_state("tracking", seconds(120)));
  const auto after = site.next_setup();
  ASSERT_TRUE(after.is_object()) << "no set-up after moved";
  EXPECT_EQ(after["gyro_constant_source"], "calibration") << after.dump();
  EXPECT_EQ(after["gyro_calibration"], id);
  EXPECT_NEAR(after["gyro_constant_arcsec"].get<double>(), delta, 1e-6);

  // A restart takes the latest accepted calibration from the database. As a backsight on one
  // control point the orientation is the gyro's: its error against the truth is one run's error
  // plus the calibration's, within 3 * sqrt(10^2 + sigma_mean^2).
  ASSERT_TRUE(site.in_state("tracking", seconds(120)));
  EXPECT_EQ(site.serve->stop(), 0);
  auto& st = site.config["stations"][0];
  st["control_points"] = json::array({"CP-R1"});
  st["setup_method"] = "backsight";
  site.start();
  json backsight;
  ASSERT_TRUE(eventually(
      [&] {
        for (const auto& s : site.setups())
          if (s["method"] == "backsight") backsight = s;
        return backsight.is_object();
      },
      seconds(150), milliseconds(250)));
  EXPECT_EQ(backsight["gyro_calibration"], id) << backsight.dump();
  EXPECT_EQ(backsight["gyro_constant_source"], "calibration");
  const double omega_true = site.sim->truth()["station"]["orientation_rad"].get<double>();
  const double omega = backsight["omega_deg"].get<double>() * 3.14159265358979323846 / 180.0;
  const double error = angle_arcsec(omega, omega_true);
  const double bound = 3.0 * std::hypot(run_sigma_arcsec, nominal);
  std::printf("backsight set-up on calibration %lld: orientation error %.2f\" (bound %.2f\")\n",
              static_cast<long long>(id), error, bound);
  EXPECT_LT(std::abs(error), bound);
  EXPECT_EQ(site.serve->stop(), 0);
}

TEST(E2ECalibration, ALinkLossMidCalibrationStoresNothingAndTheStationRecovers) {
  calibration_site site;
  ASSERT_TRUE(site.in_state("tracking", seconds(180))) << site.view().dump();
  const auto started = site.calibrate(R"({"runs": 5})");
  ASSERT_EQ(started.status, 202) << started.body;
  ASSERT_TRUE(eventually(
      [&] {
        const auto v = site.view();
        return v["state"] == "calibrating_gyro" && v["calibration"]["done"].get<int>() >= 1;
      },
      seconds(60), milliseconds(100)))
      << site.view().dump();
  ASSERT_EQ(site.sim->control("/fault/drop"), 200);
  // The station sets up again and tracks.
  ASSERT_TRUE(site.ws->wait_for(
      [&](const auto& m) {
        const auto states = states_of(m, site.station);
        return std::find(states.begin(), states.end(), "disconnected") != states.end();
      },
      seconds(60)));
  ASSERT_TRUE(site.in_state("tracking", seconds(180))) << site.view().dump();
  EXPECT_TRUE(site.calibrations().empty()) << site.calibrations().dump();
  EXPECT_EQ(
      db_count(db_url(), "SELECT count(*) FROM gyro_calibrations WHERE station = $1", site.station),
      0);
  // It said so.
  bool said = false;
  for (const auto& m : site.ws->messages())
    if (m.value("reason", "").find("gyro calibration abandoned after") != std::string::npos)
      said = true;
  EXPECT_TRUE(said);
  // The set-up after the loss uses the configured constant.
  const auto setups = site.setups();
  ASSERT_FALSE(setups.empty());
  EXPECT_EQ(setups.back()["gyro_constant_source"], "config");
  EXPECT_EQ(site.serve->stop(), 0);
}

}  // namespace
}  // namespace gyrorts::e2e

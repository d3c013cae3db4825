// profiles_test.cpp: the demo face with each instrument family gyrorts-sim plays (with and without
// the gyro and the levelling device, PowerSearch and TMC_GetFullMeas), against the simulator's
// truth; and the orientation from control points alone over many set-ups.
#include "service/hub/fix_json.hpp"
#include "sim_harness.hpp"
#include "tests/support/http_client.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

namespace gyrorts::testing {
namespace {

// A second roadway control point 40 m outby of the station (grid azimuth 300 deg), beside CP-R1.
const nlohmann::json second_control_point = {
    {"id", "CP-R2"}, {"northing", 4374028.68}, {"easting", 482766.33}, {"height", -470.5}};

// The demo scene played by `profile`, with the second control point. Without a levelling device
// the instrument stands as it was levelled by hand on its bracket: within the compensator's range.
nlohmann::json scene_for(const std::string& profile, bool lock = true) {
  auto scene = read_json(std::string(GYRORTS_SOURCE_DIR) + "/config/scenes/demo-face.json");
  scene["instrument"]["profile"] = profile;
  scene["instrument"]["lock"] = lock;
  auto cp = second_control_point;
  cp["prism_constant"] = 0.0;
  cp["reflector_height"] = 0.0;
  scene["control_points"].push_back(cp);
  if (profile != "gyro-rts") {
    scene["station"]["tilt_x_arcsec"] = 50;
    scene["station"]["tilt_y_arcsec"] = -35;
    scene["station"]["advance"]["tilt_sigma_arcsec"] = 20;
  }
  return scene;
}

// The demo config on `port`, its station on both control points (a free station; with a gyro, the
// gyro's orientation weighted in), the gyro and the levelling device found at connect.
nlohmann::json config_doc(std::uint16_t port, double cp_sigma = 0.002) {
  auto doc = read_json(std::string(GYRORTS_SOURCE_DIR) + "/config/demo-face.json");
  doc["control_points"].push_back(second_control_point);
  for (auto& c : doc["control_points"])
    c["sigma"] = {{"northing", cp_sigma}, {"easting", cp_sigma}, {"height", cp_sigma}};
  auto& station = doc["stations"][0];
  station["instrument"]["port"] = port;
  station["control_points"] = nlohmann::json::array({"CP-R1", "CP-R2"});
  station["setup_method"] = "free_station";
  station.erase("gyro");
  station.erase("levelling");
  return doc;
}

service::service_config config_for(std::uint16_t port) {
  return service::parse_config(config_doc(port));
}

bool has_event(const std::vector<service::station_event>& events, const std::string& text) {
  return std::any_of(events.begin(), events.end(),
                     [&](const auto& e) { return e.reason.find(text) != std::string::npos; });
}

// Each fix against the truth the simulator served it from (joined by the slope distance).
struct accuracy {
  std::vector<double> errors;  // m, 3D
  std::map<int, int> rpcs;     // the measuring RPC of every served observation of the shearer
};

accuracy check_against_truth(const std::vector<service::fix>& fixes,
                             const std::filesystem::path& truth_log) {
  accuracy out;
  std::map<long long, geo::grid_point> served;
  std::ifstream in(truth_log);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("kind", "") != "observation" || !j["prism"].is_string() ||
        j.value("prism", "") != "shearer-1" || !j.contains("served") ||
        !j["served"]["slope"].is_number() || !j["true_at_distance"].is_object())
      continue;
    ++out.rpcs[j.value("rpc", 0)];
    const auto& t = j["true_at_distance"];
    served[std::llround(j["served"]["slope"].get<double>() * 1e4)] = {
        t["northing"].get<double>(), t["easting"].get<double>(), t["height"].get<double>()};
  }
  for (const auto& f : fixes) {
    const auto it = served.find(std::llround(f.observation.slope * 1e4));
    if (it == served.end()) continue;
    const auto& p = it->second;
    out.errors.push_back(std::sqrt(std::pow(f.position.northing - p.northing, 2) +
                                   std::pow(f.position.easting - p.easting, 2) +
                                   std::pow(f.position.height - p.height, 2)));
  }
  std::sort(out.errors.begin(), out.errors.end());
  return out;
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  return sorted[std::min(sorted.size() - 1,
                         static_cast<std::size_t>(q * static_cast<double>(sorted.size())))];
}

struct profile_case {
  std::string profile;
  bool gyro;
  bool levelling_device;
  bool power_search;
  int measuring_rpc;  // TMC_GetFullMeas 2167, or TMC_GetSimpleMea 2108 without it
  bool lock = true;   // the ATR lock option
  std::string name() const { return profile + (lock ? "" : "-without-lock"); }
};

class InstrumentProfile : public ::testing::TestWithParam<profile_case> {};

TEST_P(InstrumentProfile, TheDemoFaceTracksWithinACentimetre) {
  const auto& c = GetParam();
  const auto dir = temp_dir("profile-" + c.name());
  const auto scene_path = dir / "scene.json";
  write_json(scene_path, scene_for(c.profile, c.lock));
  const auto truth_log = dir / "truth.jsonl";
  sim_process sim(scene_path, truth_log);
  std::vector<service::fix> fixes;
  {
    service_harness h(config_for(sim.geocom_port));
    // Without a lock a sight comes before every measurement, about 1 Hz here: fewer fixes.
    const std::size_t wanted = c.lock ? 200 : 100;
    const bool tracked =
        h.wait_for([wanted](const auto& f, const auto&) { return f.size() >= wanted; },
                   std::chrono::seconds(240));
    const auto events = h.events();
    // The station's story on failure, or when asked (GYRORTS_TEST_EVENTS=1), with the seconds
    // from the first event.
    if (!tracked || ::testing::Test::HasFailure() || std::getenv("GYRORTS_TEST_EVENTS"))
      for (const auto& e : events)
        std::printf("event %7.3f s %s -> %s: %s\n",
                    std::chrono::duration<double>(e.t - events.front().t).count(),
                    e.from_state.c_str(), e.state.c_str(), e.reason.c_str());
    ASSERT_TRUE(tracked) << c.profile << " never tracked";
    // What the station found at connect, in its connected event and in its view.
    const std::string found =
        std::string("gyro: ") + (c.gyro ? "yes" : "none") +
        " (found), levelling: " + (c.levelling_device ? "levelling device" : "compensator") +
        " (found), PowerSearch: " + (c.power_search ? "yes" : "no") +
        ", lock: " + (c.lock ? "yes" : "no");
    EXPECT_TRUE(has_event(events, found)) << found;
    const auto view = h.nodes().find("face-1")->view();
    ASSERT_TRUE(view.capabilities.has_value());
    EXPECT_EQ(view.capabilities->gyro, c.gyro);
    EXPECT_EQ(view.capabilities->levelling_device, c.levelling_device);
    EXPECT_EQ(view.capabilities->power_search, c.power_search);
    EXPECT_EQ(view.capabilities->lock, c.lock);
    // The identity read at connect: the simulator's firmware and its device configuration.
    ASSERT_TRUE(view.instrument.has_value());
    EXPECT_EQ(view.instrument->firmware, "1.0.0");
    EXPECT_EQ(view.instrument->device_class, c.profile == "tps1200" ? 203 : 600);
    ASSERT_TRUE(view.instrument->device_options.has_value());
    EXPECT_EQ((*view.instrument->device_options & 0x800u) != 0, c.power_search);
    EXPECT_EQ(has_event(events, "no gyro: the orientation comes from the control points"), !c.gyro);
    EXPECT_EQ(has_event(events, "(compensator)"), !c.levelling_device);
    // The support does not move in this scene: turning the telescope is no tilt jump.
    EXPECT_FALSE(has_event(events, "the support moved"));
    EXPECT_EQ(h.setups().size(), 1u);

    const auto truth = nlohmann::json::parse(http_get(sim.control_port, "/truth").body);
    ASSERT_FALSE(h.setups().empty());
    const auto setup = h.setups().back();
    EXPECT_EQ(setup.method, c.gyro ? "free_station_gyro" : "free_station");
    EXPECT_NEAR(setup.northing, truth["station"]["northing"].get<double>(), 0.005);
    EXPECT_NEAR(setup.easting, truth["station"]["easting"].get<double>(), 0.005);
    EXPECT_NEAR(setup.height, truth["station"]["height"].get<double>(), 0.005);
    fixes = h.fixes();
  }
  EXPECT_EQ(sim.stop(), 0);
  const auto a = check_against_truth(fixes, truth_log);
  ASSERT_GT(a.errors.size(), fixes.size() / 2);
  const double span =
      fixes.size() < 2
          ? 0.0
          : std::chrono::duration<double>(fixes.back().measured_at - fixes.front().measured_at)
                .count();
  std::printf("%s: %zu fixes (%.1f Hz), 3D error median %.1f mm, 95%% %.1f mm, max %.1f mm\n",
              c.name().c_str(), a.errors.size(),
              span > 0 ? static_cast<double>(fixes.size() - 1) / span : 0.0,
              quantile(a.errors, 0.5) * 1000.0, quantile(a.errors, 0.95) * 1000.0,
              a.errors.back() * 1000.0);
  EXPECT_LT(quantile(a.errors, 0.95), 0.01);
  // Every observation of the shearer came from the RPC the family has.
  ASSERT_FALSE(a.rpcs.empty());
  EXPECT_EQ(a.rpcs.begin()->first, c.measuring_rpc);
  EXPECT_EQ(a.rpcs.size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Families, InstrumentProfile,
                         ::testing::Values(profile_case{"gyro-rts", true, true, true, 2167},
                                           profile_case{"ts", false, false, true, 2167},
                                           profile_case{"tps1200", false, false, false, 2108},
                                           profile_case{"ts", false, false, true, 2167, false}),
                         [](const auto& info) {
                           std::string name = info.param.name();
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// Without a gyro, over 50 set-ups on the same two control points: the orientation's error stays
// within 3 sigma of its stated sigma (allowing the 0.3 % of a normal distribution beyond it), and
// the sigma is not inflated either (the errors' RMS is not far below it). The simulator's marks
// are exact, so the configuration says so (0.1 mm): the sigma is then the measurements' alone, the
// part that differs from one set-up to the next. No target, and a quicker ATR, so that a set-up
// takes a second or two.
TEST(OrientationWithoutGyro, FiftySetUpsAgreeWithTheirSigma) {
  const auto dir = temp_dir("profile-omega");
  const auto scene_path = dir / "scene.json";
  auto scene = scene_for("ts");
  scene["atr"]["search_s"] = 0.2;
  scene["power_search"]["duration_s"] = 0.4;
  write_json(scene_path, scene);
  sim_process sim(scene_path, dir / "truth.jsonl");
  const auto truth = nlohmann::json::parse(http_get(sim.control_port, "/truth").body);
  const double omega_true = truth["station"]["orientation_rad"].get<double>();
  std::vector<double> normalised;
  {
    auto doc = config_doc(sim.geocom_port, 0.0001);
    doc["stations"][0]["targets"] = nlohmann::json::array();
    service_harness h(service::parse_config(doc));
    const auto registered = [](const std::vector<service::station_event>& events) {
      return std::count_if(events.begin(), events.end(), [](const auto& e) {
        return e.from_state == "registering_control_point" && e.state == "set_up";
      });
    };
    for (int i = 0; i < 50; ++i) {
      const auto before = registered(h.events());
      // Set up anew (and, with no target, waiting there: "moved" is valid).
      const bool set_up = h.wait_for(
          [&](const auto&, const auto& events) {
            return registered(events) > before && events.back().state == "set_up";
          },
          std::chrono::seconds(120));
      ASSERT_TRUE(set_up) << "set-up " << i;
      const auto s = h.setups().back();
      const double sigma = std::sqrt(s.covariance[15]);
      ASSERT_GT(sigma, 0.0);
      normalised.push_back(geo::angle_difference(s.omega, omega_true) / sigma);
      ASSERT_TRUE(h.command("face-1", "moved").has_value()) << "set-up " << i;
    }
  }
  EXPECT_EQ(sim.stop(), 0);
  const auto within = std::count_if(normalised.begin(), normalised.end(),
                                    [](double w) { return std::abs(w) <= 3.0; });
  double rms = 0.0;
  for (const double w : normalised) rms += w * w;
  rms = std::sqrt(rms / static_cast<double>(normalised.size()));
  std::printf("omega without gyro: %td of %zu within 3 sigma, RMS of the normalised errors %.2f\n",
              within, normalised.size(), rms);
  EXPECT_GE(within, 48);
  EXPECT_GT(rms, 0.3);
  EXPECT_LT(rms, 1.6);
}

}  // namespace
}  // namespace gyrorts::testing

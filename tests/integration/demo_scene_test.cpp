// demo_scene_test.cpp: the demo face end to end (occlusion, support advance, dropped link, reboot).
#include "service/hub/fix_json.hpp"
#include "sim_harness.hpp"
#include "tests/support/http_client.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace gyrorts::testing {
namespace {

service::service_config demo_config(std::uint16_t port) {
  auto doc = read_json(std::string(GYRORTS_SOURCE_DIR) + "/config/demo-face.json");
  doc["stations"][0]["instrument"]["port"] = port;
  return service::parse_config(doc);
}

bool any_event(const std::vector<service::station_event>& events, std::size_t from,
               const std::string& text) {
  for (std::size_t i = from; i < events.size(); ++i)
    if (events[i].reason.find(text) != std::string::npos) return true;
  return false;
}

// Waits until `n` more fixes arrived after the first `after`.
bool fixes_resume(service_harness& h, std::size_t after, std::size_t n, std::chrono::seconds t) {
  return h.wait_for([&](const auto& fixes, const auto&) { return fixes.size() >= after + n; }, t);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

TEST(DemoScene, TrackingSurvivesOcclusionAdvanceDropAndReboot) {
  const auto dir = temp_dir("demo");
  const auto truth_log = dir / "truth.jsonl";
  sim_process sim(std::string(GYRORTS_SOURCE_DIR) + "/config/scenes/demo-face.json", truth_log);
  std::vector<service::fix> fixes;
  {
    service_harness h(demo_config(sim.geocom_port));
    // On failure, the station's story: every event with its reason.
    struct dump_on_failure {
      service_harness& harness;
      ~dump_on_failure() {
        if (!::testing::Test::HasFailure()) return;
        for (const auto& e : harness.events())
          std::printf("event %s -> %s: %s\n", e.from_state.c_str(), e.state.c_str(),
                      e.reason.c_str());
      }
    } dump{h};
    ASSERT_TRUE(fixes_resume(h, 0, 50, std::chrono::seconds(120))) << "never started tracking";

    // 1. The support leg: the shearer passes behind it; the lock is lost and re-acquired.
    ASSERT_TRUE(h.wait_for(
        [](const auto&, const auto& events) { return any_event(events, 0, "found by prediction"); },
        std::chrono::seconds(300)))
        << "no re-acquisition from the Kalman prediction";
    EXPECT_TRUE(any_event(h.events(), 0, "lost"));
    ASSERT_TRUE(fixes_resume(h, h.fixes().size(), 20, std::chrono::seconds(60)));

    // 2. The support advances: a tilt jump, set up again, tracking resumes with a new set-up.
    const auto setups_before = h.setups().size();
    auto events_before = h.events().size();
    ASSERT_EQ(http_post(sim.control_port, "/station/advance").status, 200);
    ASSERT_TRUE(h.wait_for(
        [&](const auto&, const auto& events) {
          return any_event(events, events_before, "the support moved");
        },
        std::chrono::seconds(30)));
    ASSERT_TRUE(fixes_resume(h, h.fixes().size(), 20, std::chrono::seconds(120)));
    ASSERT_GT(h.setups().size(), setups_before);
    const auto truth = nlohmann::json::parse(http_get(sim.control_port, "/truth").body);
    const auto setup = h.setups().back();
    EXPECT_NEAR(setup.northing, truth["station"]["northing"].get<double>(), 0.01);
    EXPECT_NEAR(setup.easting, truth["station"]["easting"].get<double>(), 0.01);
    EXPECT_NEAR(setup.height, truth["station"]["height"].get<double>(), 0.01);
    EXPECT_EQ(h.fixes().back().setup_id, setup.id);

    // 3. The link drops: reconnect, set up again, resume.
    events_before = h.events().size();
    ASSERT_EQ(http_post(sim.control_port, "/fault/drop").status, 200);
    ASSERT_TRUE(h.wait_for(
        [&](const auto&, const auto& events) {
          return any_event(events, events_before, "link_lost") ||
                 std::any_of(events.begin() + static_cast<std::ptrdiff_t>(events_before),
                             events.end(), [](const auto& e) { return e.state == "disconnected"; });
        },
        std::chrono::seconds(30)));
    ASSERT_TRUE(fixes_resume(h, h.fixes().size(), 20, std::chrono::seconds(120)));

    // 4. The instrument reboots (busy for 5 s, loses lock and set-up): resume again.
    events_before = h.events().size();
    ASSERT_EQ(http_post(sim.control_port, "/fault/reboot", R"({"busy_s": 5})").status, 200);
    ASSERT_TRUE(h.wait_for(
        [&](const auto&, const auto& events) { return events.size() > events_before + 2; },
        std::chrono::seconds(30)));
    ASSERT_TRUE(fixes_resume(h, h.fixes().size(), 20, std::chrono::seconds(150)));
    fixes = h.fixes();
    if (::testing::Test::HasFailure())
      for (const auto& e : h.events())
        std::printf("event %s -> %s: %s\n", e.from_state.c_str(), e.state.c_str(),
                    e.reason.c_str());
  }
  EXPECT_EQ(sim.stop(), 0);

  std::set<std::int64_t> seqs;
  for (const auto& f : fixes) EXPECT_TRUE(seqs.insert(f.seq).second) << "seq repeated " << f.seq;

  // Accuracy of the moving target: each fix joined to the observation the simulator served
  // (same slope distance), against the truth at the distance epoch.
  std::map<long long, std::pair<geo::grid_point, std::string>> served;
  std::ifstream in(truth_log);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("kind", "") != "observation" || !j["prism"].is_string() ||
        j.value("prism", "") != "shearer-1" || !j.contains("served"))
      continue;
    const auto& t = j["true_at_distance"];
    served[std::llround(j["served"]["slope"].get<double>() * 1e4)] = {
        {t["northing"].get<double>(), t["easting"].get<double>(), t["height"].get<double>()},
        j["t_distance"].get<std::string>()};
  }
  std::vector<double> errors, epoch_errors;
  for (const auto& f : fixes) {
    const auto it = served.find(std::llround(f.observation.slope * 1e4));
    if (it == served.end()) continue;
    const auto& p = it->second.first;
    errors.push_back(std::sqrt(std::pow(f.position.northing - p.northing, 2) +
                               std::pow(f.position.easting - p.easting, 2) +
                               std::pow(f.position.height - p.height, 2)));
    if (const auto t = service::parse_utc(it->second.second))
      epoch_errors.push_back(std::abs(std::chrono::duration<double>(f.measured_at - *t).count()));
  }
  ASSERT_GT(errors.size(), fixes.size() / 2);
  std::printf("demo: %zu fixes, median 3D error %.1f mm, median epoch error %.1f ms\n",
              fixes.size(), median(errors) * 1000.0, median(epoch_errors) * 1000.0);
  // 4" of gyro constant error and 15" of run scatter at up to 200 m, 1 mm coordinates.
  EXPECT_LT(median(errors), 0.03);
  // The epoch of a fix is the distance epoch (instrument time), not the receipt time.
  EXPECT_LT(median(epoch_errors), 0.010);
}

}  // namespace
}  // namespace gyrorts::testing

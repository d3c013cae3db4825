// paper_scene_test.cpp: the paper's experiment end to end: gyrorts-sim over TCP, the automatic mode
// sets up on BS1 and tracks 508-1..508-4 in turn; accuracy against the simulator's truth log.
#include "service/analysis/track_analysis.hpp"
#include "sim_harness.hpp"

#include "geo/angles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace gyrorts::testing {
namespace {

const std::vector<std::string> paper_targets{"508-1", "508-2", "508-3", "508-4"};
constexpr std::size_t fixes_per_target = 18;

service::service_config paper_config(std::uint16_t port, const std::string& method) {
  auto doc = read_json(std::string(GYRORTS_SOURCE_DIR) + "/config/paper-2023.json");
  auto& st = doc["stations"][0];
  st["instrument"]["port"] = port;
  st["track_duration_s"] = 7;
  st["setup_method"] = method;
  if (method == "free_station") st["control_points"] = {"BS1", "BS2"};
  return service::parse_config(doc);
}

struct run_result {
  std::map<std::string, service::track_analysis> per_target;
  std::vector<service::fix> fixes;
  std::vector<service::setup_record> setups;
};

run_result run_paper_scene(const std::string& method) {
  const auto dir = temp_dir("paper-" + method);
  const auto truth_log = dir / "truth.jsonl";
  sim_process sim(std::string(GYRORTS_SOURCE_DIR) + "/config/scenes/paper-2023.json", truth_log);
  run_result out;
  {
    service_harness service(paper_config(sim.geocom_port, method));
    const bool done = service.wait_for(
        [](const std::vector<service::fix>& fixes, const auto&) {
          std::map<std::string, std::size_t> n;
          for (const auto& f : fixes) ++n[f.target];
          for (const auto& t : paper_targets)
            if (n[t] < fixes_per_target) return false;
          return true;
        },
        std::chrono::seconds(240));
    EXPECT_TRUE(done) << "the automatic mode did not track all four targets in time";
    out.fixes = service.fixes();
    out.setups = service.setups();
  }
  EXPECT_EQ(sim.stop(), 0);

  // The truth: what the simulator says each observed prism really was.
  std::map<std::string, geo::grid_point> truth;
  for (const auto& o : read_truth_log(truth_log)) truth[o.prism] = o.position;
  const auto cfg = paper_config(1, method);
  const auto* bs1 = cfg.find_control_point("BS1");
  const geo::grid_point control{bs1->northing, bs1->easting, bs1->height};
  for (const auto& t : paper_targets) {
    std::vector<geo::grid_point> positions;
    for (const auto& f : out.fixes)
      if (f.target == t) positions.push_back(f.position);
    if (positions.empty() || !truth.count(t)) continue;
    const auto a = service::analyse_track(t, positions, truth.at(t), control);
    std::printf("%s %s: n %zu, distance %.3f m, RMSE 3D %.2f mm, relative %.4e, gyro %.1f\"\n",
                method.c_str(), t.c_str(), a.n, a.distance_from_control_point, a.rmse_3d * 1000.0,
                a.relative_rmse, a.gyro_error_arcsec);
    out.per_target.emplace(t, a);
  }
  return out;
}

// The paper's printed relative RMSE per target (Table 2, tests/data/paper-tables.csv), 1e-4.
std::map<std::string, double> paper_relative_rmse() {
  std::ifstream in(std::string(GYRORTS_TEST_DATA_DIR) + "/paper-tables.csv");
  std::string line, header;
  std::map<std::string, double> out;
  std::vector<std::string> columns;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (columns.empty()) {
      columns = cells;
      continue;
    }
    const auto at = std::find(columns.begin(), columns.end(), "relative_rmse_1e-4");
    const auto i = static_cast<std::size_t>(at - columns.begin());
    if (at != columns.end() && i < cells.size()) out[cells[0]] = std::stod(cells[i]);
  }
  return out;
}

void expect_sequence_never_repeats(const std::vector<service::fix>& fixes) {
  std::set<std::int64_t> seen;
  std::int64_t last = 0;
  for (const auto& f : fixes) {
    EXPECT_TRUE(seen.insert(f.seq).second) << "seq " << f.seq << " repeated";
    EXPECT_GT(f.seq, last);
    last = f.seq;
  }
}

TEST(PaperScene, BacksightGivesThePapersRelativeError) {
  const auto run = run_paper_scene("backsight");
  ASSERT_EQ(run.per_target.size(), paper_targets.size());
  ASSERT_FALSE(run.setups.empty());
  EXPECT_EQ(run.setups.front().method, "backsight");
  expect_sequence_never_repeats(run.fixes);
  // The scene's gyro is off the constant the config assumes by (true - assumed), with a scatter per
  // run. An orientation error rotates the target about BS1, so relative RMSE = tan(offset +- 3
  // sigma), the paper's 2.3-2.6e-4; the ellipse's gyro estimate (Table 4) recovers the offset.
  const auto scene = read_json(std::string(GYRORTS_SOURCE_DIR) + "/config/scenes/paper-2023.json");
  const auto config = read_json(std::string(GYRORTS_SOURCE_DIR) + "/config/paper-2023.json");
  const double offset_arcsec = scene.at("gyro").at("true_constant_arcsec").get<double>() -
                               config.at("stations").at(0).at("gyro_constant_arcsec").get<double>();
  const double spread_arcsec = 3.0 * scene.at("gyro").at("run_sigma_arcsec").get<double>();
  const double expected = std::tan(geo::arcsec_to_rad(offset_arcsec));
  const double spread = geo::arcsec_to_rad(spread_arcsec);
  double previous_distance = 0.0;
  for (const auto& [id, a] : run.per_target) {
    SCOPED_TRACE(id);
    EXPECT_GE(a.n, fixes_per_target);
    EXPECT_NEAR(a.relative_rmse, expected, spread);
    EXPECT_NEAR(a.gyro_error_arcsec, offset_arcsec, spread_arcsec);
    // The vertical is not affected by the gyro: millimetres, as in Table 2.
    EXPECT_LT(a.rmse_height, 0.004);
    EXPECT_GT(a.distance_from_control_point, previous_distance - 20.0);
    previous_distance = a.distance_from_control_point;
  }
  // Within the range of the paper's own relative RMSEs (Table 2) ...
  const auto paper = paper_relative_rmse();
  ASSERT_EQ(paper.size(), paper_targets.size());
  const auto [lo, hi] = std::minmax_element(
      paper.begin(), paper.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  for (const auto& [id, a] : run.per_target) {
    EXPECT_GE(a.relative_rmse * 1e4, lo->second) << id;
    EXPECT_LE(a.relative_rmse * 1e4, hi->second) << id;
  }
  // ... and the error grows with the distance from BS1 from target to target, as in Table 2.
  for (std::size_t i = 1; i < paper_targets.size(); ++i)
    EXPECT_LT(run.per_target.at(paper_targets[i - 1]).rmse_3d,
              run.per_target.at(paper_targets[i]).rmse_3d)
        << paper_targets[i];
}

TEST(PaperScene, FreeStationOnTwoControlPointsRemovesTheGyroError) {
  const auto run = run_paper_scene("free_station");
  ASSERT_EQ(run.per_target.size(), paper_targets.size());
  ASSERT_FALSE(run.setups.empty());
  EXPECT_EQ(run.setups.front().method, "free_station");
  expect_sequence_never_repeats(run.fixes);
  for (const auto& [id, a] : run.per_target) {
    SCOPED_TRACE(id);
    EXPECT_LT(a.relative_rmse, 2e-5);
  }
}

}  // namespace
}  // namespace gyrorts::testing

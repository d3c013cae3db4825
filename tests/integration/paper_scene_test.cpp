// paper_scene_test.cpp: the paper's experiment end to end: gyrorts-sim over TCP, the automatic mode
// sets up on BS1 and tracks 508-1..508-4; the error must be the set-up's orientation error alone.
#include "service/analysis/track_analysis.hpp"
#include "sim_harness.hpp"

#include "geo/angles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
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

// What the simulator's truth log says: each prism's true mark, the circle's true orientation
// (grid azimuth of hz = 0, omega_true) while the prism was observed, and the north seeks in order.
struct run_truth {
  std::map<std::string, geo::grid_point> mark;
  std::map<std::string, std::set<double>> orientation;
  std::vector<nlohmann::json> north_seeks;
};

run_truth read_run_truth(const std::filesystem::path& path) {
  run_truth out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    const auto kind = j.value("kind", "");
    if (kind == "north_seek") out.north_seeks.push_back(j);
    if (kind != "observation" || !j.at("prism").is_string()) continue;
    const auto id = j.at("prism").get<std::string>();
    const auto& t = j.at("true");
    out.mark[id] = {t.at("northing").get<double>(), t.at("easting").get<double>(),
                    t.at("height").get<double>()};
    out.orientation[id].insert(j.at("station_truth").at("orientation_rad").get<double>());
  }
  return out;
}

struct run_result {
  std::map<std::string, service::track_analysis> per_target;
  std::map<std::string, std::set<std::int64_t>> setup_ids;  // the set-ups each target's fixes used
  std::vector<service::fix> fixes;
  std::vector<service::setup_record> setups;
  run_truth truth;
  geo::grid_point bs1;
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

  out.truth = read_run_truth(truth_log);
  const auto cfg = paper_config(1, method);
  const auto* bs1 = cfg.find_control_point("BS1");
  out.bs1 = {bs1->northing, bs1->easting, bs1->height};
  for (const auto& t : paper_targets) {
    std::vector<geo::grid_point> positions;
    for (const auto& f : out.fixes)
      if (f.target == t) {
        positions.push_back(f.position);
        out.setup_ids[t].insert(f.setup_id);
      }
    if (positions.empty() || !out.truth.mark.count(t)) continue;
    const auto a = service::analyse_track(t, positions, out.truth.mark.at(t), out.bs1);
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

constexpr double two_pi = 2.0 * std::numbers::pi;

// The orientation error the gyro handed the service for one north seek: the run's own error
// (served minus true gyro azimuth) and the gyro constant the service assumes minus the true one.
double gyro_given_error(const nlohmann::json& north_seek, double assumed_constant) {
  const double run = north_seek.at("gyro_azimuth").get<double>() -
                     north_seek.at("true_gyro_azimuth").get<double>();
  return std::remainder(run + assumed_constant - north_seek.at("true_constant_rad").get<double>(),
                        two_pi);
}

// The paper's scene sets the gyro so that the set-up's orientation error is about the paper's
// estimated gyro error; a backsight carries that error to every target as a rotation about BS1
// (Eq. 3, 5, 8). So the test checks that gyrorts adds nothing beyond it:
// (a) relative RMSE (RMSE 3D / distance from BS1) = tan(delta omega) within 5 %, with delta omega
//     = omega of the service's set-up - omega_true of the simulator's truth log;
// (b) the major axis of the horizontal error ellipse lies across the sight from BS1, perpendicular
//     to it within 3 (F / E) sqrt(1/n + 1/3): the records' own scatter (about F each, n of them)
//     and the backsight's scatter (the mean of three sights to BS1, an offset common to all
//     targets) move the end of the error vector, of length E, sideways;
// (c) delta omega is the error the gyro handed over (its run's error and the constant it was
//     assumed to have) within the angle resolution (0.1 mgon): nothing added by Eq. 2 (the site's
//     convergence, 50 m from the station's, differs from it by 0.06").
// The paper's printed range (Table 2) is printed beside, not asserted.
TEST(PaperScene, BacksightErrorIsTheSetupsOrientationErrorAlone) {
  const auto run = run_paper_scene("backsight");
  ASSERT_EQ(run.per_target.size(), paper_targets.size());
  ASSERT_FALSE(run.setups.empty());
  EXPECT_EQ(run.setups.front().method, "backsight");
  expect_sequence_never_repeats(run.fixes);
  ASSERT_EQ(run.truth.north_seeks.size(), run.setups.size())
      << "one north seek per set-up expected (the set-ups are matched to them in order)";
  const auto config = read_json(std::string(GYRORTS_SOURCE_DIR) + "/config/paper-2023.json");
  const double assumed_constant =
      geo::arcsec_to_rad(config.at("stations").at(0).at("gyro_constant_arcsec").get<double>());
  const auto paper = paper_relative_rmse();
  const double resolution = geo::gon_to_rad(0.1e-3);  // 0.1 mgon, the scene's angle resolution

  std::printf("%-6s %4s %9s %8s %9s %9s %6s %8s %8s %6s %5s %9s %8s\n", "target", "n", "dist(m)",
              "dw(\")", "rel(e-4)", "tan(e-4)", "ratio", "phi(deg)", "perp(deg)", "diff", "tol",
              "gyro(\")", "paper");
  for (const auto& id : paper_targets) {
    SCOPED_TRACE(id);
    const auto& a = run.per_target.at(id);
    EXPECT_GE(a.n, fixes_per_target);
    ASSERT_EQ(run.setup_ids.at(id).size(), 1u) << "the target's fixes span several set-ups";
    const auto setup_id = *run.setup_ids.at(id).begin();
    const auto setup = std::find_if(run.setups.begin(), run.setups.end(),
                                    [&](const auto& s) { return s.id == setup_id; });
    ASSERT_NE(setup, run.setups.end());
    const auto& omega_true = run.truth.orientation.at(id);
    ASSERT_EQ(omega_true.size(), 1u) << "the circle turned while the target was tracked";
    const double delta_omega = std::remainder(setup->omega - *omega_true.begin(), two_pi);

    // (a) The geometry: a rotation by delta omega about BS1 moves a point at distance d by
    // 2 d sin(delta omega / 2) = d tan(delta omega) to within (delta omega)^2.
    const auto& truth = run.truth.mark.at(id);
    const double dn = truth.northing - run.bs1.northing;
    const double de = truth.easting - run.bs1.easting;
    const double expected = std::tan(std::abs(delta_omega));
    EXPECT_NEAR(a.relative_rmse / expected, 1.0, 0.05)
        << "relative RMSE " << a.relative_rmse << ", tan(delta omega) " << expected;

    // (b) Across the sight from BS1: the major axis (an axis, so modulo pi) against the azimuth
    // perpendicular to BS1 -> target.
    const double across = std::atan2(de, dn) + std::numbers::pi / 2.0;
    const double diff = std::remainder(a.ellipse_phi - across, std::numbers::pi);
    const double tolerance = 3.0 * (a.ellipse_minor / a.ellipse_major) *
                             std::sqrt(1.0 / static_cast<double>(a.n) + 1.0 / 3.0);
    EXPECT_LE(std::abs(diff), tolerance)
        << "major axis " << geo::rad_to_deg(a.ellipse_phi) << " deg, across the sight "
        << geo::rad_to_deg(across) << " deg";

    // (c) The orientation error is the gyro's own.
    const auto index = static_cast<std::size_t>(setup - run.setups.begin());
    const double given = gyro_given_error(run.truth.north_seeks.at(index), assumed_constant);
    EXPECT_NEAR(delta_omega, given, resolution)
        << "delta omega " << geo::rad_to_arcsec(delta_omega) << "\", the gyro's error "
        << geo::rad_to_arcsec(given) << "\"";

    // The vertical is not affected by the orientation: millimetres, as in Table 2.
    EXPECT_LT(a.rmse_height, 0.004);

    std::printf("%-6s %4zu %9.3f %8.3f %9.4f %9.4f %6.4f %8.3f %8.3f %6.3f %5.2f %9.3f %8.4f\n",
                id.c_str(), a.n, std::hypot(dn, de), geo::rad_to_arcsec(delta_omega),
                a.relative_rmse * 1e4, expected * 1e4, a.relative_rmse / expected,
                geo::rad_to_deg(a.ellipse_phi),
                geo::rad_to_deg(std::remainder(across, std::numbers::pi)), geo::rad_to_deg(diff),
                geo::rad_to_deg(tolerance), geo::rad_to_arcsec(given),
                paper.count(id) ? paper.at(id) : std::nan(""));
  }
  // Printed only: the paper's own range of relative RMSE (Table 2), for comparison.
  if (!paper.empty()) {
    const auto [lo, hi] =
        std::minmax_element(paper.begin(), paper.end(),
                            [](const auto& x, const auto& y) { return x.second < y.second; });
    std::printf("the paper's relative RMSE (Table 2): %.4f-%.4fe-4 (printed, not asserted)\n",
                lo->second, hi->second);
  }
}

TEST(PaperScene, FreeStationOnTwoControlPointsRemovesTheGyroError) {
  const auto run = run_paper_scene("free_station");
  ASSERT_EQ(run.per_target.size(), paper_targets.size());
  ASSERT_FALSE(run.setups.empty());
  EXPECT_EQ(run.setups.front().method, "free_station_gyro");  // the first set-up runs the gyro
  expect_sequence_never_repeats(run.fixes);
  for (const auto& [id, a] : run.per_target) {
    SCOPED_TRACE(id);
    EXPECT_LT(a.relative_rmse, 2e-5);
  }
}

}  // namespace
}  // namespace gyrorts::testing

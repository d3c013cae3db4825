// track_analysis_test.cpp: Tables 2-4 of a synthetic track against a computation from first
// principles (Eq. 21-24 written out here), the paper's Table 4 from its Table 3, and the tables.
#include "service/analysis/track_analysis.hpp"
#include "service/analysis/report_tables.hpp"
#include "tests/analysis/first_principles.hpp"
#include "tests/analysis/synthetic_tracks.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

namespace gyrorts::testing {
namespace {

TEST(TrackAnalysis, EqualsAComputationFromFirstPrinciples) {
  const static_track t = make_static_track(1500, 50.0, 7);
  const auto a = service::analyse_track("508-x", t.positions, t.truth, t.control);

  const expected_tables x = expected_from_first_principles(t.positions, t.truth, t.control);
  EXPECT_EQ(a.n, t.positions.size());
  expect_relative(a.rmse_north, x.rmse_north, "rmse_north");
  expect_relative(a.rmse_east, x.rmse_east, "rmse_east");
  expect_relative(a.rmse_height, x.rmse_height, "rmse_height");
  expect_relative(a.rmse_3d, x.rmse_3d, "rmse_3d");
  expect_relative(a.distance_from_control_point, x.distance, "distance");
  expect_relative(a.relative_rmse, x.relative_rmse, "relative_rmse");
  expect_relative(a.covariance[0], x.q_nn, "Qnn");
  expect_relative(a.covariance[1], x.q_ee, "Qee");
  expect_relative(a.covariance[2], x.q_ne, "Qne");
  expect_relative(a.ellipse_major, x.major, "E");
  expect_relative(a.ellipse_minor, x.minor, "F");
  expect_relative(a.ellipse_phi, x.phi, "phi");
  expect_relative(a.gyro_error_arcsec, x.gyro_arcsec, "gyro");
  // The synthetic orientation error was 50": the estimate recovers it within the noise.
  EXPECT_NEAR(a.gyro_error_arcsec, 50.0, 3.0);
}

TEST(TrackAnalysis, TheJsonHasTheIssuesKeys) {
  const static_track t = make_static_track(200, 30.0, 3);
  const auto a = service::analyse_track("508-x", t.positions, t.truth, t.control);
  const auto j = service::to_json(a);
  for (const char* key : {"n", "rmse_east", "rmse_north", "rmse_height", "rmse_3d", "relative_rmse",
                          "distance_from_control_point", "ellipse", "gyro_error_arcsec"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"major", "minor", "phi_rad"}) EXPECT_TRUE(j["ellipse"].contains(key));
  EXPECT_EQ(j["n"], 200);
  EXPECT_EQ(j["rmse_3d"].get<double>(), a.rmse_3d);
  EXPECT_EQ(j["ellipse"]["phi_rad"].get<double>(), a.ellipse_phi);
}

TEST(TrackAnalysis, AnEmptyTrackIsRefused) {
  EXPECT_THROW(service::analyse_track("x", {}, {}, {1, 1, 1}), std::invalid_argument);
}

// Table 4 = atan(E / distance) of Table 3's E and Table 2's distance; RMSE 3D^2 = the sum of the
// axes'; relative = 3D / distance. Each to the rounding of the printed digits.
TEST(PaperTables, Table4FollowsFromTable3AndTable2) {
  const auto rows =
      service::read_paper_tables(std::string(GYRORTS_TEST_DATA_DIR) + "/paper-tables.csv");
  ASSERT_EQ(rows.size(), 4u);
  std::vector<std::string> ellipse_off_rmse;
  for (const auto& r : rows) {
    SCOPED_TRACE(r.target);
    const double gyro = std::atan(r.ellipse_major_m / r.distance_m) * arcsec_per_rad;
    // E is printed to 1e-5 m: half of that, seen from the distance, plus Table 4's own rounding.
    EXPECT_NEAR(gyro, r.gyro_error_arcsec, 0.5e-5 / r.distance_m * arcsec_per_rad + 0.5e-4);
    // Eq. 23/24: E^2 + F^2 = Qnn + Qee = RMSE north^2 + RMSE east^2 (Table 3 against Table 2).
    const double horizontal = std::hypot(r.rmse_north_cm, r.rmse_east_cm) / 100.0;
    if (std::abs(std::hypot(r.ellipse_major_m, r.ellipse_minor_m) - horizontal) > 1e-5)
      ellipse_off_rmse.push_back(r.target);
    EXPECT_NEAR(std::sqrt(r.rmse_north_cm * r.rmse_north_cm + r.rmse_east_cm * r.rmse_east_cm +
                          r.rmse_height_cm * r.rmse_height_cm),
                r.rmse_3d_cm, 1e-4);
    EXPECT_NEAR(r.rmse_3d_cm / 100.0 / r.distance_m * 1e4, r.relative_rmse_1e4, 1e-4);
  }
  // The paper's own inconsistency: 508-4's E (3.440 cm) is 1.04 mm larger than its Table 2 RMSEs
  // allow (3.336 cm); with that E its Table 4 would read 53.8" rather than 55.5". The other three
  // rows agree to their printed digits (docs/reproduction.md).
  EXPECT_EQ(ellipse_off_rmse, std::vector<std::string>{"508-4"});
}

TEST(ReportTables, ShowOurRowsWithThePapersBeneath) {
  const static_track t = make_static_track(300, 50.0, 11);
  auto a = service::analyse_track("508-1", t.positions, t.truth, t.control);
  const std::vector<service::track_analysis> rows{a};
  const auto paper =
      service::read_paper_tables(std::string(GYRORTS_TEST_DATA_DIR) + "/paper-tables.csv");
  const std::string md = service::format_tables(rows, service::report_format::markdown, paper);
  char gyro[32];
  std::snprintf(gyro, sizeof gyro, "%.4f",
                std::atan(a.ellipse_major / a.distance_from_control_point) * arcsec_per_rad);
  EXPECT_NE(md.find(gyro), std::string::npos) << md;
  EXPECT_NE(md.find("| 508-1 (paper) | 0.01757 | 76.588 | 47.3191 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| --- | ---: |"), std::string::npos);
  const std::string text = service::format_tables(rows, service::report_format::table);
  EXPECT_EQ(text.find('|'), std::string::npos);
  EXPECT_NE(text.find(gyro), std::string::npos);
}

TEST(ReportTables, RenderTableAlignsColumns) {
  const std::string t =
      service::render_table({{"a", "bb"}, {"ccc", "d"}}, service::report_format::table);
  EXPECT_EQ(t, "a    bb\n-------\nccc   d\n");
}

}  // namespace
}  // namespace gyrorts::testing

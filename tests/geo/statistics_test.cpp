// statistics_test.cpp: Eq. 21-24 and the paper's Tables 2 and 4 recomputed from paper-tables.csv.
#include "geo/statistics.hpp"
#include "geo/angles.hpp"
#include "tests/geo/test_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace gyrorts::geo {
namespace {

// Rounds to the number of decimals a printed value has.
double round_like(double value, const std::string& printed) {
  const auto dot = printed.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale;
}

TEST(Statistics, Table2RelativeRmseToThePrintedDigits) {
  const auto rows = test::read_reference_csv("paper-tables.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& row : rows) {
    const double rmse_m = test::number(row, "rmse_3d_cm") / 100.0;
    const double rel = relative_rmse(rmse_m, test::number(row, "distance_from_bs1_m"));
    const std::string& printed = row.at("relative_rmse_1e-4");
    EXPECT_DOUBLE_EQ(round_like(rel * 1e4, printed), std::stod(printed)) << row.at("target");
    // The 3D column is the root sum of squares of the axis columns, within the rounding of the
    // printed inputs (half a unit each, propagated) and of the printed result.
    const double e = test::number(row, "rmse_east_cm");
    const double n = test::number(row, "rmse_north_cm");
    const double z = test::number(row, "rmse_z_cm");
    const double total = std::sqrt(e * e + n * n + z * z);
    const double half_unit = 0.00005;
    EXPECT_NEAR(total, test::number(row, "rmse_3d_cm"), half_unit * (1.0 + (e + n + z) / total))
        << row.at("target");
  }
}

TEST(Statistics, Table4GyroErrorsFromTable3ToThePrintedDigits) {
  for (const auto& row : test::read_reference_csv("paper-tables.csv")) {
    const double g = gyro_error_estimate(test::number(row, "ellipse_major_m"),
                                         test::number(row, "distance_from_bs1_m"));
    const std::string& printed = row.at("gyro_error_arcsec");
    EXPECT_DOUBLE_EQ(round_like(rad_to_arcsec(g), printed), std::stod(printed)) << row.at("target");
  }
  // docs/method.md, "Accuracy statistics", worked example: 0.01757 m at 76.588 m is 47.3191".
  EXPECT_NEAR(rad_to_arcsec(gyro_error_estimate(0.01757, 76.588)), 47.3191, 0.00005);
}

TEST(Statistics, ErrorAndRmse) {
  const grid_point truth{100.0, 200.0, 10.0};
  EXPECT_DOUBLE_EQ(error_3d({103.0, 204.0, 10.0}, truth), 5.0);
  const std::vector<grid_point> records{
      {101.0, 200.0, 10.0}, {99.0, 200.0, 10.0}, {100.0, 203.0, 10.0}, {100.0, 200.0, 8.0}};
  // Squared errors 1, 1, 9, 4: RMSE = sqrt(15 / 4).
  EXPECT_DOUBLE_EQ(rmse(records, truth), std::sqrt(15.0 / 4.0));
  const axis_rmse axes = rmse_per_axis(records, truth);
  EXPECT_DOUBLE_EQ(axes.north, std::sqrt(2.0 / 4.0));
  EXPECT_DOUBLE_EQ(axes.east, std::sqrt(9.0 / 4.0));
  EXPECT_DOUBLE_EQ(axes.height, std::sqrt(4.0 / 4.0));
  EXPECT_THROW((void)rmse({}, truth), std::invalid_argument);
  EXPECT_THROW((void)relative_rmse(1.0, 0.0), std::invalid_argument);
}

TEST(Statistics, Eq23CentresOnTheTruthAndDividesByN) {
  const grid_point truth{0.0, 0.0, 0.0};
  // Two records with the same bias: about the mean the covariance would be zero.
  const std::vector<grid_point> records{{0.02, 0.01, 0.0}, {0.02, 0.01, 5.0}};
  const Eigen::Matrix2d q = covariance_about_truth(records, truth);
  EXPECT_DOUBLE_EQ(q(0, 0), 0.0004);
  EXPECT_DOUBLE_EQ(q(1, 1), 0.0001);
  EXPECT_DOUBLE_EQ(q(0, 1), 0.0002);
  EXPECT_DOUBLE_EQ(q(1, 0), 0.0002);
  // Divided by n, not n - 1: one record at 3 cm north gives 9 cm^2.
  EXPECT_DOUBLE_EQ(covariance_about_truth(std::vector<grid_point>{{0.03, 0.0, 0.0}}, truth)(0, 0),
                   0.0009);
}

TEST(Statistics, Eq24EllipseOfARotatedCovariance) {
  // Build Q = R diag(E^2, F^2) R^T with the major axis at phi from north towards east.
  for (const double phi : {-0.08945, 0.2689, 1.2, -1.3}) {
    const double e = 0.01757;
    const double f = 0.0004934;
    Eigen::Matrix2d r;
    r << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
    const Eigen::Matrix2d q = r * Eigen::Vector2d(e * e, f * f).asDiagonal() * r.transpose();
    const error_ellipse el = error_ellipse_of(q);
    EXPECT_NEAR(el.major, e, 1e-12);
    EXPECT_NEAR(el.minor, f, 1e-12);
    EXPECT_NEAR(el.phi, phi, 1e-9);
    EXPECT_GE(el.major, el.minor);
    // Eq. 24d holds as printed.
    EXPECT_NEAR(std::tan(2.0 * el.phi), 2.0 * q(0, 1) / (q(0, 0) - q(1, 1)), 1e-6);
  }
}

}  // namespace
}  // namespace gyrorts::geo

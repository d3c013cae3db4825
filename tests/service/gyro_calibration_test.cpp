// gyro_calibration_test.cpp: the gyro constant from north seeks on a station oriented from
// control points. The expected figures are worked out by hand in the comments, from the inputs.
#include "service/records/gyro_calibration.hpp"

#include "geo/angles.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace gyrorts::service::records {
namespace {

using geo::arcsec_to_rad;
using geo::deg_to_rad;
using geo::rad_to_arcsec;

north_seek_run seek(double hz_deg, double gyro_azimuth_arcsec, double sigma_arcsec) {
  north_seek_run r;
  r.hz = deg_to_rad(hz_deg);
  r.gyro_azimuth = arcsec_to_rad(gyro_azimuth_arcsec);
  r.sigma = arcsec_to_rad(sigma_arcsec);
  return r;
}

// omega 30 deg, convergence 0.5 deg = 1800". The telescope stops near hz 330 deg, where
// hz + omega is 360 deg (the wrap at 0/360 deg):
//   run 1: hz 330.00 deg -> hz + omega =    0"; Delta =    0 + 1800 - 1650 = 150"
//   run 2: hz 329.90 deg -> hz + omega = -360"; Delta = -360 + 1800 - 1280 = 160"
//   run 3: hz 330.10 deg -> hz + omega = +360"; Delta =  360 + 1800 - 2020 = 140"
//   run 4: hz 330.05 deg -> hz + omega = +180"; Delta =  180 + 1800 - 1825 = 155"
//   run 5: hz 329.95 deg -> hz + omega = -180"; Delta = -180 + 1800 - 1475 = 145"
// mean 150"; residuals 0, 10, -10, 5, -5"; s = sqrt(250 / 4) = 7.905694"; sigma of the mean
// s / sqrt(5) = 3.535534"; sigma0 10" (reported), w = r / (10 sqrt(1 - 1/5)) = r / 8.944272:
// 0, 1.118034, -1.118034, 0.559017, -0.559017; sigma_omega 3" -> total sqrt(12.5 + 9) = 4.636809".
std::vector<north_seek_run> five_runs() {
  return {seek(330.0, 1650, 10), seek(329.9, 1280, 10), seek(330.1, 2020, 10),
          seek(330.05, 1825, 10), seek(329.95, 1475, 10)};
}

calibration_station station_at(double omega_deg, double convergence_arcsec,
                               double sigma_omega_arcsec = 0.0) {
  calibration_station s;
  s.omega = deg_to_rad(omega_deg);
  s.convergence = arcsec_to_rad(convergence_arcsec);
  s.sigma_omega = arcsec_to_rad(sigma_omega_arcsec);
  s.fallback_sigma = arcsec_to_rad(15.0);
  return s;
}

TEST(GyroCalibration, EachRunsDeltaIsHzPlusOmegaPlusConvergenceMinusTheGyroAzimuth) {
  const auto runs = five_runs();
  const double expected[] = {150, 160, 140, 155, 145};
  for (std::size_t i = 0; i < runs.size(); ++i)
    EXPECT_NEAR(rad_to_arcsec(delta_of_run(runs[i], deg_to_rad(30.0), arcsec_to_rad(1800.0))),
                expected[i], 1e-6)
        << "run " << i + 1;
}

TEST(GyroCalibration, MeanSigmaOfTheMeanResidualsAndWOfFiveRuns) {
  const auto runs = five_runs();
  const auto c = calibrate_gyro(station_at(30.0, 1800.0, 3.0), runs);
  EXPECT_NEAR(rad_to_arcsec(c.gyro_constant), 150.0, 1e-6);
  EXPECT_NEAR(rad_to_arcsec(c.sigma_single), 7.905694, 1e-5);
  EXPECT_NEAR(rad_to_arcsec(c.sigma_mean), 3.535534, 1e-5);
  EXPECT_NEAR(rad_to_arcsec(c.sigma_apriori), 10.0, 1e-9);
  EXPECT_NEAR(rad_to_arcsec(c.sigma_orientation), 3.0, 1e-9);
  EXPECT_NEAR(rad_to_arcsec(c.sigma_total), 4.636809, 1e-5);
  ASSERT_EQ(c.runs.size(), 5u);
  const double residuals[] = {0, 10, -10, 5, -5};
  const double w[] = {0, 1.118034, -1.118034, 0.559017, -0.559017};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(rad_to_arcsec(c.runs[i].residual), residuals[i], 1e-6) << "run " << i + 1;
    EXPECT_NEAR(c.runs[i].w, w[i], 1e-5) << "run " << i + 1;
  }
  EXPECT_TRUE(c.passed());
  EXPECT_FALSE(c.suspect.has_value());
}

// omega 0, convergence 0, hz 10 deg: the gyro azimuth is 10 deg - Delta.
// Delta 150, 152, 148, 151, 149, 180": mean 930 / 6 = 155"; residuals -5, -3, -7, -4, -6, 25";
// sigma0 5" -> sigma of a residual 5 sqrt(5/6) = 4.564355"; w6 = 25 / 4.564355 = 5.477226 > 3.29,
// the largest: run 6 is the suspect; w3 = -7 / 4.564355 = -1.533623.
TEST(GyroCalibration, ARunFarFromTheOthersFailsTheWTestAndIsNamed) {
  std::vector<north_seek_run> runs;
  for (double delta : {150.0, 152.0, 148.0, 151.0, 149.0, 180.0})
    runs.push_back(seek(10.0, 36000.0 - delta, 5.0));
  const auto c = calibrate_gyro(station_at(0.0, 0.0), runs);
  EXPECT_NEAR(rad_to_arcsec(c.gyro_constant), 155.0, 1e-6);
  ASSERT_TRUE(c.suspect.has_value());
  EXPECT_EQ(*c.suspect, 5u);
  EXPECT_NEAR(c.runs[5].w, 5.477226, 1e-5);
  EXPECT_NEAR(c.runs[2].w, -1.533623, 1e-5);
  EXPECT_FALSE(c.passed());

  gyro_calibration_record record;
  record.id = 7;
  record.result = c;
  const auto refusal = acceptance_refusal(record);
  ASSERT_TRUE(refusal.has_value());
  EXPECT_NE(refusal->find("run 6 fails the outlier test (|w| 5.48 > 3.29)"), std::string::npos)
      << *refusal;
  const auto test = outlier_test_json(c);
  EXPECT_EQ(test["suspect_run"], 6);
  EXPECT_EQ(test["passed"], false);
}

// hz 180 deg, gyro azimuth +10" and -10" (omega and convergence 0): Delta 180 deg - 10" and
// -180 deg + 10", 20" apart the short way round: the mean is half a turn (+-180 deg), residuals
// -10" and +10", s = sqrt(200 / 1) = 14.142136", sigma of the mean 14.142136 / sqrt(2) = 10".
TEST(GyroCalibration, RunsEitherSideOfHalfATurnAverageTheShortWayRound) {
  const std::vector<north_seek_run> runs = {seek(180.0, 10.0, 0.0), seek(180.0, -10.0, 0.0)};
  const auto c = calibrate_gyro(station_at(0.0, 0.0), runs);
  EXPECT_NEAR(std::abs(rad_to_arcsec(c.gyro_constant)), 180.0 * 3600.0, 1e-6);
  EXPECT_NEAR(rad_to_arcsec(c.sigma_single), 14.142136, 1e-5);
  EXPECT_NEAR(rad_to_arcsec(c.sigma_mean), 10.0, 1e-5);
  // No sigma reported: the fallback (15") is sigma0.
  EXPECT_NEAR(rad_to_arcsec(c.sigma_apriori), 15.0, 1e-9);
}

TEST(GyroCalibration, OneRunIsNotACalibration) {
  const std::vector<north_seek_run> one = {seek(0.0, 0.0, 10.0)};
  EXPECT_THROW(calibrate_gyro(station_at(0.0, 0.0), one), std::invalid_argument);
}

TEST(GyroCalibration, AnAcceptedCalibrationIsNotAcceptedAgain) {
  gyro_calibration_record record;
  record.id = 3;
  record.result = calibrate_gyro(station_at(30.0, 1800.0), five_runs());
  EXPECT_FALSE(acceptance_refusal(record).has_value());
  record.accepted = true;
  EXPECT_EQ(acceptance_refusal(record).value_or(""), "gyro calibration 3 is already accepted");
}

TEST(GyroCalibration, TheJsonIsInArcsecondsAndDegrees) {
  gyro_calibration_record record;
  record.id = 12;
  record.station = "face-1";
  record.serial = "1000001";
  record.by = "surveyor Li";
  record.at = station_at(30.0, 1800.0, 3.0);
  record.result = calibrate_gyro(record.at, five_runs());
  const auto j = to_json(record);
  EXPECT_EQ(j["id"], 12);
  EXPECT_EQ(j["instrument"]["serial"], "1000001");
  EXPECT_EQ(j["runs"], 5);
  EXPECT_NEAR(j["gyro_constant_arcsec"].get<double>(), 150.0, 1e-6);
  EXPECT_NEAR(j["sigma_mean_arcsec"].get<double>(), 3.535534, 1e-5);
  EXPECT_NEAR(j["location"]["omega_deg"].get<double>(), 30.0, 1e-9);
  EXPECT_NEAR(j["location"]["convergence_arcsec"].get<double>(), 1800.0, 1e-9);
  ASSERT_EQ(j["run_values"].size(), 5u);
  EXPECT_NEAR(j["run_values"][1]["delta_arcsec"].get<double>(), 160.0, 1e-6);
  EXPECT_NEAR(j["run_values"][1]["residual_arcsec"].get<double>(), 10.0, 1e-6);
  EXPECT_EQ(j["outlier_test"]["test"], "baarda_w");
  EXPECT_EQ(j["outlier_test"]["passed"], true);
  EXPECT_TRUE(j["outlier_test"]["suspect_run"].is_null());
  EXPECT_EQ(j["accepted"], false);
  EXPECT_TRUE(j["accepted_at"].is_null());
}

}  // namespace
}  // namespace gyrorts::service::records

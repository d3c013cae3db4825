// gyro_calibrations_test.cpp: a station's gyro calibrations in PostgreSQL: stored and read back
// as they were (computed again from the stored runs), listed per station and serial, accepted
// once, and the latest accepted one per serial; sites kept apart.
#include "service/store/gyro_calibrations.hpp"
#include "geo/angles.hpp"
#include "tests/store/test_support.hpp"

#include <gtest/gtest.h>

namespace gyrorts::store_test {
namespace {

namespace store = service::store;
namespace records = service::records;
using geo::arcsec_to_rad;
using geo::rad_to_arcsec;

// Three runs giving Delta 150", 160", 140" (omega 0, convergence 0, hz 0: alpha = -Delta).
records::gyro_calibration_record calibration(const std::string& site, const std::string& station,
                                             const std::string& serial, double offset_arcsec) {
  records::gyro_calibration_record r;
  r.site = site;
  r.station = station;
  r.serial = serial;
  r.instrument_name = "TS60G";
  r.t = std::chrono::system_clock::now();
  r.by = "surveyor Li";
  r.northing = 4374008.7;
  r.easting = 482801.0;
  r.height = -468.2;
  r.setup = 17;
  r.at.sigma_omega = arcsec_to_rad(2.0);
  r.at.fallback_sigma = arcsec_to_rad(15.0);
  std::vector<records::north_seek_run> runs;
  for (double delta : {150.0, 160.0, 140.0}) {
    records::north_seek_run run;
    run.gyro_azimuth = arcsec_to_rad(-(delta + offset_arcsec));
    run.sigma = arcsec_to_rad(10.0);
    runs.push_back(run);
  }
  r.result = records::calibrate_gyro(r.at, runs);
  return r;
}

class GyroCalibrations : public ::testing::Test {
 protected:
  void SetUp() override { migrate(db.url()); }
  scratch_db db;
};

TEST_F(GyroCalibrations, StoredListedAcceptedOnceAndTheLatestAcceptedPerSerial) {
  const auto a = store::store_gyro_calibration(db.url(), calibration("s", "face-1", "100", 0));
  const auto b = store::store_gyro_calibration(db.url(), calibration("s", "face-1", "100", 4));
  const auto c = store::store_gyro_calibration(db.url(), calibration("s", "face-2", "200", 8));
  store::store_gyro_calibration(db.url(), calibration("other", "face-1", "100", 20));
  ASSERT_GT(a.id, 0);
  EXPECT_GT(b.id, a.id);

  store::gyro_calibration_filter f;
  f.site = "s";
  EXPECT_EQ(store::gyro_calibrations(db.url(), f).size(), 3u);
  f.station = "face-1";
  const auto face1 = store::gyro_calibrations(db.url(), f);
  ASSERT_EQ(face1.size(), 2u);
  EXPECT_EQ(face1[0].id, a.id);
  // Read back as stored: the figures are computed again from the stored runs.
  const auto& r = face1[0];
  EXPECT_EQ(r.serial, "100");
  EXPECT_EQ(r.instrument_name, "TS60G");
  EXPECT_EQ(r.by, "surveyor Li");
  EXPECT_EQ(r.setup, 17);
  EXPECT_DOUBLE_EQ(r.northing, 4374008.7);
  EXPECT_NEAR(rad_to_arcsec(r.result.gyro_constant), 150.0, 1e-9);
  EXPECT_NEAR(rad_to_arcsec(r.result.sigma_mean), 10.0 / std::sqrt(3.0), 1e-9);  // s = 10"
  EXPECT_NEAR(rad_to_arcsec(r.at.sigma_omega), 2.0, 1e-12);
  EXPECT_EQ(r.result.runs.size(), 3u);
  EXPECT_FALSE(r.accepted);
  EXPECT_FALSE(r.accepted_at.has_value());
  f.station.reset();
  f.serial = "200";
  ASSERT_EQ(store::gyro_calibrations(db.url(), f).size(), 1u);
  EXPECT_EQ(store::gyro_calibrations(db.url(), f)[0].id, c.id);
  EXPECT_EQ(store::all_gyro_calibrations(db.url(), std::string("100")).size(), 3u);

  EXPECT_TRUE(store::accepted_gyro_constants(db.url(), "s").empty());
  const auto accepted = store::accept_gyro_calibration(db.url(), "s", b.id, "engineer Wang");
  ASSERT_TRUE(accepted.has_value());
  EXPECT_TRUE(accepted->accepted);
  EXPECT_EQ(accepted->accepted_by, "engineer Wang");
  EXPECT_TRUE(accepted->accepted_at.has_value());
  EXPECT_FALSE(store::accept_gyro_calibration(db.url(), "s", b.id, "again").has_value());
  // Another site's id is not this site's.
  EXPECT_FALSE(store::gyro_calibration(db.url(), "other", b.id).has_value());
  // The latest accepted per serial: b, then a accepted later wins.
  auto latest = store::accepted_gyro_constants(db.url(), "s");
  ASSERT_EQ(latest.size(), 1u);
  EXPECT_EQ(latest[0].id, b.id);
  EXPECT_NEAR(rad_to_arcsec(latest[0].result.gyro_constant), 154.0, 1e-9);
  ASSERT_TRUE(store::accept_gyro_calibration(db.url(), "s", a.id, "engineer Wang").has_value());
  ASSERT_TRUE(store::accept_gyro_calibration(db.url(), "s", c.id, "engineer Wang").has_value());
  latest = store::accepted_gyro_constants(db.url(), "s");
  ASSERT_EQ(latest.size(), 2u);
  EXPECT_EQ(latest[0].serial, "100");
  EXPECT_EQ(latest[0].id, a.id);
  EXPECT_EQ(latest[1].id, c.id);
}

}  // namespace
}  // namespace gyrorts::store_test

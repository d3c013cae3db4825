// record_equality.hpp: field-by-field comparison of fixes, events and set-ups for the store tests.
#pragma once

#include "service/fix.hpp"
#include "service/setup_record.hpp"
#include "service/station_event.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gyrorts::store_test {

// Exact equality of every field (doubles compared bit for bit through ==).
inline void expect_same(const service::fix& a, const service::fix& b) {
  EXPECT_EQ(a.station, b.station);
  EXPECT_EQ(a.target, b.target);
  EXPECT_EQ(a.setup_id, b.setup_id);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.measured_at, b.measured_at);
  EXPECT_EQ(a.received_at, b.received_at);
  EXPECT_EQ(a.observation.hz, b.observation.hz);
  EXPECT_EQ(a.observation.v, b.observation.v);
  EXPECT_EQ(a.observation.slope, b.observation.slope);
  EXPECT_EQ(a.position.northing, b.position.northing);
  EXPECT_EQ(a.position.easting, b.position.easting);
  EXPECT_EQ(a.position.height, b.position.height);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.smoothed.northing, b.smoothed.northing);
  EXPECT_EQ(a.smoothed.easting, b.smoothed.easting);
  EXPECT_EQ(a.smoothed.height, b.smoothed.height);
  EXPECT_EQ(a.quality, b.quality);
  // Unknown (NaN) on both sides counts as the same.
  const auto same = [](double x, double y) {
    return (std::isnan(x) && std::isnan(y)) || x == y;
  };
  EXPECT_TRUE(same(a.geodetic.latitude, b.geodetic.latitude)) << a.geodetic.latitude;
  EXPECT_TRUE(same(a.geodetic.longitude, b.geodetic.longitude)) << a.geodetic.longitude;
  EXPECT_TRUE(same(a.geodetic.ellipsoidal_height, b.geodetic.ellipsoidal_height))
      << a.geodetic.ellipsoidal_height;
}

inline void expect_same(const service::station_event& a, const service::station_event& b) {
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.station, b.station);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.from_state, b.from_state);
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.role, b.role);
}

// residuals_json is compared by the caller (the database normalises JSON text).
inline void expect_same(const service::target_fix& a, const service::target_fix& b) {
  EXPECT_EQ(a.target, b.target);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.position.northing, b.position.northing);
  EXPECT_EQ(a.position.easting, b.position.easting);
  EXPECT_EQ(a.position.height, b.position.height);
  EXPECT_EQ(a.geodetic.latitude, b.geodetic.latitude);
  EXPECT_EQ(a.geodetic.longitude, b.geodetic.longitude);
  EXPECT_EQ(a.geodetic.ellipsoidal_height, b.geodetic.ellipsoidal_height);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.stations, b.stations);
  EXPECT_EQ(a.updated_by, b.updated_by);
}

inline void expect_same_but_residuals(const service::setup_record& a,
                                      const service::setup_record& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.station, b.station);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.northing, b.northing);
  EXPECT_EQ(a.easting, b.easting);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.omega, b.omega);
  EXPECT_EQ(a.convergence, b.convergence);
  EXPECT_EQ(a.gyro_constant, b.gyro_constant);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.sigma0, b.sigma0);
  EXPECT_EQ(a.quality, b.quality);
  EXPECT_EQ(a.control_points_version, b.control_points_version);
  EXPECT_EQ(a.gyro_calibration, b.gyro_calibration);
}

}  // namespace gyrorts::store_test

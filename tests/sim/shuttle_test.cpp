// shuttle_test.cpp: the shearer's kinematics: trapezoidal speed, dwell, reversal, start offset.
#include "drivers/sim/shuttle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace gyrorts::sim {
namespace {

path_params straight(double length, double speed, double accel, double dwell, double start = 0.0) {
  path_params p;
  p.points = {{100.0, 200.0, 5.0}, {100.0 + length * 0.6, 200.0 + length * 0.8, 5.0}};
  p.speed = speed;
  p.accel = accel;
  p.dwell = dwell;
  p.start = start;
  return p;
}

TEST(Shuttle, TrapezoidalLegTimesFromTheKinematics) {
  // 100 m at 0.5 m/s with 0.1 m/s^2: 5 s to reach cruise over 1.25 m, each end.
  const shuttle s(straight(100.0, 0.5, 0.1, 5.0));
  const double expected_leg = 2.0 * 5.0 + (100.0 - 2.0 * 1.25) / 0.5;
  EXPECT_NEAR(s.length(), 100.0, 1e-9);
  EXPECT_NEAR(s.leg_duration(), expected_leg, 1e-9);
  EXPECT_NEAR(s.period(), 2.0 * (expected_leg + 5.0), 1e-9);
  EXPECT_NEAR(s.station_at(0.0), 0.0, 1e-12);
  EXPECT_NEAR(s.station_at(5.0), 1.25, 1e-9);
  EXPECT_NEAR(s.station_at(expected_leg), 100.0, 1e-9);
  EXPECT_NEAR(s.station_at(expected_leg + 2.5), 100.0, 1e-9);  // dwelling at the far end
  EXPECT_NEAR(s.station_at(2.0 * expected_leg + 5.0), 0.0, 1e-9);
  EXPECT_NEAR(s.station_at(s.period() + 5.0), 1.25, 1e-9);  // periodic
}

TEST(Shuttle, SpeedIntegratesToPositionAndStaysWithinCruise) {
  const shuttle s(straight(30.0, 0.15, 0.05, 3.0, 12.0));
  const double dt = 0.001;
  double integrated = s.station_at(0.0);
  double travelled = 0.0, max_speed = 0.0;
  bool reversed = false;
  for (double t = 0.0; t < s.period(); t += dt) {
    const double v = 0.5 * (s.speed_at(t) + s.speed_at(t + dt));
    integrated += v * dt;
    travelled += std::abs(v) * dt;
    max_speed = std::max(max_speed, std::abs(s.speed_at(t)));
    if (s.speed_at(t) < 0.0) reversed = true;
    ASSERT_NEAR(integrated, s.station_at(t + dt), 1e-4) << t;
  }
  EXPECT_TRUE(reversed);
  EXPECT_NEAR(travelled, 60.0, 1e-3);  // there and back
  EXPECT_LE(max_speed, 0.15 + 1e-12);
  EXPECT_NEAR(max_speed, 0.15, 1e-6);
}

TEST(Shuttle, TriangularProfileWhenThePathIsShort) {
  // 1 m with 0.1 m/s^2 never reaches 1 m/s: the peak is sqrt(a L).
  const shuttle s(straight(1.0, 1.0, 0.1, 0.0));
  EXPECT_NEAR(s.leg_duration(), 2.0 * std::sqrt(1.0 / 0.1), 1e-9);
  EXPECT_NEAR(s.speed_at(s.leg_duration() / 2.0), std::sqrt(0.1), 1e-9);
  EXPECT_NEAR(s.station_at(s.leg_duration() / 2.0), 0.5, 1e-9);
}

TEST(Shuttle, StartOffsetAndPolylineInterpolation) {
  path_params p;
  p.points = {{0.0, 0.0, 0.0}, {10.0, 0.0, 1.0}, {10.0, 10.0, 2.0}};
  p.speed = 2.0;
  p.start = 15.0;
  const shuttle s(p);
  EXPECT_NEAR(s.length(), std::hypot(10.0, 1.0) * 2.0, 1e-12);
  EXPECT_NEAR(s.station_at(0.0), 15.0, 1e-9);
  const auto mid = s.point_along(std::hypot(10.0, 1.0));
  EXPECT_NEAR(mid.northing, 10.0, 1e-12);
  EXPECT_NEAR(mid.easting, 0.0, 1e-12);
  EXPECT_NEAR(mid.height, 1.0, 1e-12);
  const auto q = s.point_along(std::hypot(10.0, 1.0) * 1.5);
  EXPECT_NEAR(q.northing, 10.0, 1e-12);
  EXPECT_NEAR(q.easting, 5.0, 1e-12);
  EXPECT_NEAR(q.height, 1.5, 1e-12);
  // Constant speed: the first point is reached at (start + length) / speed after the far end.
  const double back_at_start = (s.length() - 15.0 + s.length()) / 2.0;
  EXPECT_NEAR(s.station_at(back_at_start), 0.0, 1e-9);
}

TEST(Shuttle, RejectsDegeneratePaths) {
  path_params p;
  p.points = {{1.0, 1.0, 1.0}};
  EXPECT_THROW(shuttle{p}, std::invalid_argument);
  p.points = {{1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}};
  EXPECT_THROW(shuttle{p}, std::invalid_argument);
}

}  // namespace
}  // namespace gyrorts::sim

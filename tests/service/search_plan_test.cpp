// search_plan_test.cpp: the target search plan as a table: which searches, where, how wide, in
// which order, computed by hand from the scene's coordinates.
#include "service/station/search_plan.hpp"
#include "geo/angles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gyrorts::service {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

double wrap(double a) {
  a = std::fmod(a, 2.0 * pi);
  return a < 0.0 ? a + 2.0 * pi : a;
}

// Station at (1000, 2000, 100), instrument 1.5 m above its mark, circle zero 30 deg east of grid
// north. The face runs east-west 40 m north of the station, 60 m long, 2 m either side, heights
// 95..105 (expected height 100); the prism is 0.2 m above the target's mark.
struct scene {
  target_config target;
  search_inputs in;
  scene() {
    target.id = "face-1";
    target.reflector_height = 0.2;
    target.region = {1040.0, 1970.0, 1040.0, 2030.0, 2.0, 95.0, 105.0};
    in.setup.station = {1000.0, 2000.0, 100.0};
    in.setup.omega = 30.0 * deg;
    in.setup.instrument_height = 1.5;
    in.instrument_height = 1.5;
    in.target = &target;
    in.reduction = {0.13, 6371000.0, 100.0, 1.0};
    in.search_window = 10.0 * deg;
    in.reacquire_window = 1.0 * deg;
    in.approx_tolerance = 3.0;
  }
};

TEST(SearchPlan, WithoutAPredictionTheConfiguredWindowThenTheCorridor) {
  const scene s;
  const auto plan = plan_target_search(s.in);
  ASSERT_EQ(plan.size(), 2u);

  // The expected position is the corridor's middle (1040, 2000, 100): due grid north, 40 m.
  const double v = std::atan2(40.0, (100.0 + 0.2) - (100.0 + 1.5));
  EXPECT_EQ(plan[0].what, "configured window");
  EXPECT_NEAR(plan[0].hz, wrap(0.0 - 30.0 * deg), 1e-12);
  EXPECT_NEAR(plan[0].v, v, 1e-12);
  EXPECT_NEAR(plan[0].window, 10.0 * deg, 1e-15);
  EXPECT_FALSE(plan[0].range);

  // The corridor's ends are at grid bearings -/+ atan(30/40) = 36.87 deg, 50 m away: the sweep is
  // centred between them, as wide as they are apart plus the search window, for 50 m less the half
  // width and the tolerance to 50 m plus both.
  const double end = std::atan2(30.0, 40.0);
  EXPECT_EQ(plan[1].what, "corridor");
  EXPECT_NEAR(plan[1].hz, wrap(0.0 - 30.0 * deg), 1e-12);
  EXPECT_NEAR(plan[1].v, v, 1e-12);
  EXPECT_NEAR(plan[1].window, 2.0 * end + 10.0 * deg, 1e-12);
  ASSERT_TRUE(plan[1].range);
  EXPECT_NEAR(plan[1].range->first, 50.0 - 2.0 - 3.0, 1e-9);
  EXPECT_NEAR(plan[1].range->second, 50.0 + 2.0 + 3.0, 1e-9);
}

TEST(SearchPlan, AnExpectedPositionIsWhereTheConfiguredWindowLooks) {
  scene s;
  s.target.expected_northing = 1040.0;
  s.target.expected_easting = 2040.0;
  s.target.expected_height = 101.0;
  const auto plan = plan_target_search(s.in);
  ASSERT_EQ(plan.size(), 2u);
  // 45 deg grid bearing, sqrt(2) * 40 m away.
  EXPECT_NEAR(plan[0].hz, 15.0 * deg, 1e-12);
  EXPECT_NEAR(plan[0].v, std::atan2(40.0 * std::sqrt(2.0), 101.2 - 101.5), 1e-12);
  // The corridor's sweep keeps the zenith angle of the expected position (its window is wider
  // than the zenith angles along a face can differ).
  EXPECT_NEAR(plan[1].v, std::atan2(40.0 * std::sqrt(2.0), 101.2 - 101.5), 1e-12);
}

TEST(SearchPlan, ARecentPredictionIsSearchedFirst) {
  scene s;
  geo::cv_kalman filter;
  // One fix at t = 1000 s, 25 m out at grid bearing atan(15/20) from the station.
  const geo::grid_point seen{1020.0, 2015.0, 99.0};
  filter.update(1000.0, seen, Eigen::Matrix3d::Identity() * 1e-4);
  s.in.filter = &filter;
  for (const double age : {0.5, 60.0, 179.0}) {
    s.in.now_s = 1000.0 + age;
    const auto plan = plan_target_search(s.in);
    ASSERT_EQ(plan.size(), 4u) << age;
    EXPECT_EQ(plan[0].what, "prediction");
    EXPECT_EQ(plan[1].what, "prediction in its distance band");
    EXPECT_EQ(plan[2].what, "configured window");
    EXPECT_EQ(plan[3].what, "corridor");
    // A single fix gives no velocity: the prediction stays where the prism was seen.
    EXPECT_NEAR(plan[0].hz, wrap(std::atan2(15.0, 20.0) - 30.0 * deg), 1e-9) << age;
    // Zenith angle over 25 m, height difference 99.2 - 101.5 (Earth curvature is < 1e-4 rad here).
    EXPECT_NEAR(plan[0].v, std::atan2(25.0, 99.2 - 101.5), 1e-4) << age;
    EXPECT_GE(plan[0].window, 1.0 * deg - 1e-15) << age;
    EXPECT_LE(plan[0].window, 10.0 * deg + 1e-15) << age;
    EXPECT_FALSE(plan[0].range);
  }
}

// After the ATR search at the prediction, a PowerSearch there as wide as the corridor (2 m either
// side, 25 m away) and within the prediction's distance band: it passes over a prism further along
// the same line of sight (the far end's control point) and finds one moved across its path.
TEST(SearchPlan, ThenAPowerSearchAtThePredictionInItsDistanceBand) {
  scene s;
  geo::cv_kalman filter;
  filter.update(1000.0, {1020.0, 2015.0, 99.0}, Eigen::Matrix3d::Identity() * 1e-4);
  s.in.filter = &filter;
  s.in.now_s = 1000.5;
  const auto plan = plan_target_search(s.in);
  ASSERT_EQ(plan.size(), 4u);
  const auto& band = plan[1];
  EXPECT_EQ(band.what, "prediction in its distance band");
  EXPECT_NEAR(band.hz, plan[0].hz, 1e-15);
  EXPECT_NEAR(band.v, plan[0].v, 1e-15);
  EXPECT_NEAR(band.window, plan[0].window + 2.0 * std::atan2(2.0, 25.0), 1e-12);
  // 0.5 s after one fix of 1 cm with the filter's velocity sigma of 0.5 m/s and 0.05 m/s^2 of
  // process noise: the horizontal sigma is sqrt(1e-4 + 0.25 dt^2 + 0.05^2 dt^4 / 4) per axis.
  const double dt = 0.5;
  const double major = std::sqrt(1e-4 + 0.25 * dt * dt + 0.0025 * dt * dt * dt * dt / 4.0);
  // The slope distance over 25 m with the prism 2.3 m below the instrument (curvature and
  // refraction change it by under 1e-4 m here).
  const double slope = std::hypot(25.0, 2.3);
  ASSERT_TRUE(band.range);
  EXPECT_NEAR(band.range->first, slope - 3.0 * major - 2.0, 1e-3);
  EXPECT_NEAR(band.range->second, slope + 3.0 * major + 2.0, 1e-3);
  // Without PowerSearch there is no such search.
  s.in.power_search = false;
  const auto atr = plan_target_search(s.in);
  EXPECT_TRUE(std::none_of(atr.begin(), atr.end(), [](const search_attempt& a) {
    return a.what == "prediction in its distance band";
  }));
}

TEST(SearchPlan, AnOldPredictionIsNotSearched) {
  scene s;
  geo::cv_kalman filter;
  filter.update(1000.0, {1020.0, 2015.0, 99.0}, Eigen::Matrix3d::Identity() * 1e-4);
  s.in.filter = &filter;
  s.in.now_s = 1000.0 + 181.0;
  const auto plan = plan_target_search(s.in);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0].what, "configured window");
  // A filter that has seen nothing is no prediction either.
  const geo::cv_kalman empty;
  s.in.filter = &empty;
  s.in.now_s = 1000.0;
  EXPECT_EQ(plan_target_search(s.in).size(), 2u);
}

TEST(SearchPlan, ThePredictionWindowIsItsThreeSigmaBetweenTheTwoConfiguredWidths) {
  const geo::grid_point station{0.0, 0.0, 0.0};
  geo::kalman_state predicted;
  predicted.position = {40.0, 0.0, 0.0};
  const auto with_sigma = [&](double sigma) {
    predicted.covariance = Eigen::Matrix<double, 6, 6>::Identity() * sigma * sigma;
    return prediction_window(predicted, station, 1.0 * deg, 10.0 * deg);
  };
  // sigma 0.5 m at 40 m: 2 atan(1.5 / 40) = 4.295 deg, inside the bounds.
  EXPECT_NEAR(with_sigma(0.5), 2.0 * std::atan(1.5 / 40.0), 1e-9);
  EXPECT_NEAR(with_sigma(0.5) / deg, 4.295, 1e-3);
  // 1 cm: 0.04 deg, raised to the re-acquisition window; 5 m: 41 deg, cut to the search window.
  EXPECT_DOUBLE_EQ(with_sigma(0.01), 1.0 * deg);
  EXPECT_DOUBLE_EQ(with_sigma(5.0), 10.0 * deg);
  // A prediction at the station itself: the widest window.
  predicted.position = {0.0, 0.0, 0.0};
  EXPECT_DOUBLE_EQ(prediction_window(predicted, station, 1.0 * deg, 10.0 * deg), 10.0 * deg);
}

// Without PowerSearch the corridor is covered by ATR windows side by side along it: every point
// of the corridor's centre line lies within one of them, and none is wider than the ATR's limit.
TEST(SearchPlan, WithoutPowerSearchTheCorridorIsSteppedWithAtrWindows) {
  scene s;
  s.in.power_search = false;
  const auto plan = plan_target_search(s.in);
  ASSERT_GT(plan.size(), 3u);
  EXPECT_EQ(plan[0].what, "configured window");
  std::vector<search_attempt> windows(plan.begin() + 1, plan.end());
  for (const auto& w : windows) {
    EXPECT_EQ(w.what, "corridor (ATR windows)");
    EXPECT_FALSE(w.range);
    EXPECT_LE(w.window, max_atr_window_deg * deg + 1e-12);
    EXPECT_GE(w.window, 10.0 * deg);
  }
  // The centre line from (1040, 1970) to (1040, 2030), height 100, seen from the station by hand.
  for (int k = 0; k <= 60; ++k) {
    const double e = 1970.0 + k;
    const double hz = wrap(std::atan2(e - 2000.0, 40.0) - 30.0 * deg);
    const double v = std::atan2(std::hypot(40.0, e - 2000.0), (100.0 + 0.2) - (100.0 + 1.5));
    const bool covered = std::any_of(windows.begin(), windows.end(), [&](const auto& w) {
      const double dhz = std::abs(std::remainder(hz - w.hz, 2.0 * pi));
      return dhz <= 0.5 * w.window && std::abs(v - w.v) <= 0.5 * w.window;
    });
    EXPECT_TRUE(covered) << "easting " << e;
  }
}

// A control point 30 m grid north-east of the station (bearing 45 deg), 2 m below the instrument.
control_point_search_inputs control_point_scene() {
  control_point_search_inputs in;
  in.station = {1000.0, 2000.0, 100.0};
  in.instrument_height = 1.5;
  const double d = 30.0 / std::sqrt(2.0);
  in.mark = {1000.0 + d, 2000.0 + d, 99.5};
  in.reflector_height = 0.0;
  in.search_window = 4.0 * deg;
  in.approx_tolerance = 2.0;
  in.distance_tolerance = 0.5;
  return in;
}

TEST(ControlPointPlan, WithAnOrientationOneWindowWhereItLooks) {
  auto in = control_point_scene();
  in.omega = 30.0 * deg;
  in.omega_uncertainty = 1.0 * deg;
  const auto plan = plan_control_point_search(in);
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_EQ(plan[0].what, "expected direction");
  EXPECT_NEAR(plan[0].hz, 15.0 * deg, 1e-12);
  EXPECT_NEAR(plan[0].v, std::atan2(30.0, 99.5 - 101.5), 1e-12);
  // The search window, the approximate position's 2 m seen at 30 m either side, the orientation's
  // uncertainty either side.
  EXPECT_NEAR(plan[0].window, 4.0 * deg + 2.0 * std::atan2(2.0, 30.0) + 2.0 * deg, 1e-12);
  EXPECT_FALSE(plan[0].range);
}

TEST(ControlPointPlan, WithoutOrientationPowerSearchSweepsTheHorizonInTheDistanceBand) {
  auto in = control_point_scene();
  const auto plan = plan_control_point_search(in);
  ASSERT_EQ(plan.size(), 6u);
  const double slope = std::hypot(30.0, 99.5 - 101.5);
  double covered = 0.0;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    EXPECT_EQ(plan[k].what, "horizon sweep (PowerSearch)");
    EXPECT_NEAR(plan[k].hz, wrap(45.0 * deg + static_cast<double>(k) * 60.0 * deg), 1e-12);
    EXPECT_NEAR(plan[k].v, std::atan2(30.0, 99.5 - 101.5), 1e-12);
    ASSERT_TRUE(plan[k].range);
    EXPECT_NEAR(plan[k].range->first, slope - 2.5, 1e-9);
    EXPECT_NEAR(plan[k].range->second, slope + 2.5, 1e-9);
    covered += plan[k].window;
  }
  EXPECT_GE(covered, 2.0 * pi);
}

TEST(ControlPointPlan, WithoutOrientationOrPowerSearchAtrWindowsGoRoundTheHorizon) {
  auto in = control_point_scene();
  in.power_search = false;
  in.omega_prior = 100.0 * deg;
  const auto plan = plan_control_point_search(in);
  ASSERT_GT(plan.size(), 2u);
  // First where the last set-up's orientation says, a little wider.
  EXPECT_EQ(plan[0].what, "last set-up's orientation");
  EXPECT_NEAR(plan[0].hz, wrap(45.0 * deg - 100.0 * deg), 1e-12);
  EXPECT_NEAR(plan[0].window,
              4.0 * deg + 2.0 * std::atan2(2.0, 30.0) + 2.0 * prior_omega_tolerance_deg * deg,
              1e-12);
  // Then round the horizon: every direction lies in a window.
  for (int a = 0; a < 360; ++a) {
    const double hz = a * deg;
    const bool covered = std::any_of(plan.begin() + 1, plan.end(), [&](const auto& w) {
      return std::abs(std::remainder(hz - w.hz, 2.0 * pi)) <= 0.5 * w.window;
    });
    EXPECT_TRUE(covered) << a << " deg";
  }
  for (auto it = plan.begin() + 1; it != plan.end(); ++it) {
    EXPECT_EQ(it->what, "horizon sweep (ATR)");
    EXPECT_FALSE(it->range);
  }
}

}  // namespace
}  // namespace gyrorts::service

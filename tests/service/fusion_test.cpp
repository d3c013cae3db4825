// fusion_test.cpp: the fused track of one target from two stations: weights, epoch order, late
// fixes, a station dropping out, gaps, and the pairwise consistency alert (expected values by
// hand).
#include "service/fusion/target_fusion.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

namespace gyrorts::service::fusion {
namespace {

using namespace std::chrono_literals;

const clock::time_point t0 =
    clock::time_point(std::chrono::sys_days(std::chrono::year(2026) / 12 / 20).time_since_epoch());

clock::time_point at(double s) {
  return t0 + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(s));
}

station_fix make(const std::string& station, double t, Eigen::Vector3d p, double sigma) {
  station_fix f;
  f.station = station;
  f.t = at(t);
  f.position = p;
  f.covariance = Eigen::Matrix3d::Identity() * sigma * sigma;
  return f;
}

const Eigen::Vector3d p0{3800000.0, 500000.0, -500.0};

TEST(FusionConsistency, ChiSquareOfTwoFixesByHand) {
  Eigen::Matrix3d ca = Eigen::Matrix3d::Zero(), cb = Eigen::Matrix3d::Zero();
  ca.diagonal() << 4e-6, 4e-6, 9e-6;
  cb.diagonal() << 4e-6, 1e-6, 16e-6;
  const Eigen::Vector3d d{0.004, -0.003, 0.01};
  const auto c = compare(p0 + d, ca, p0, cb, 16.266236);
  ASSERT_TRUE(c);
  // 0.004^2/8e-6 + 0.003^2/5e-6 + 0.01^2/25e-6 = 2 + 1.8 + 4
  EXPECT_NEAR(c->chi2, 7.8, 1e-5);  // coordinates of 3.8e6 m carry 5e-10 m of rounding
  EXPECT_NEAR(c->distance, std::sqrt(0.004 * 0.004 + 0.003 * 0.003 + 0.01 * 0.01), 1e-9);
  EXPECT_FALSE(c->failed);
  EXPECT_TRUE(compare(p0 + 2.0 * d, ca, p0, cb, 16.266236)->failed);  // 4 x 7.8 = 31.2
  EXPECT_FALSE(compare(p0, Eigen::Matrix3d::Zero(), p0, Eigen::Matrix3d::Zero(), 16.0));
}

TEST(FusionConsistency, AnAlertIsRaisedAfterEnoughFailuresAndClearedAfterAgreement) {
  consistency_params p;
  p.window = 10;
  p.alert_after = 6;
  p.clear_below = 2;
  pair_monitor m(p);
  const comparison bad{100.0, 0.05, true}, good{1.0, 0.001, false};
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(m.record("rts-2", "rts-1", bad)) << i;
  const auto raised = m.record("rts-2", "rts-1", bad);
  ASSERT_TRUE(raised);
  EXPECT_TRUE(raised->raised);
  EXPECT_EQ(raised->station_a, "rts-1");  // name order
  EXPECT_EQ(raised->station_b, "rts-2");
  EXPECT_EQ(raised->failures, 6u);
  EXPECT_TRUE(m.alerting("rts-1", "rts-2"));
  // Nine good ones leave one failure of the last ten: cleared at the ninth (1 < 2), not before.
  for (int i = 0; i < 8; ++i) EXPECT_FALSE(m.record("rts-1", "rts-2", good)) << i;
  const auto cleared = m.record("rts-1", "rts-2", good);
  ASSERT_TRUE(cleared);
  EXPECT_FALSE(cleared->raised);
  EXPECT_EQ(cleared->failures, 1u);
  EXPECT_FALSE(m.alerting("rts-2", "rts-1"));
}

TEST(Fusion, TwoFixesAtOneEpochAreWeightedByTheirCovariances) {
  target_fusion tf("shearer-1");
  // Station a: sigma 1 cm; b: 2 cm (variance 4x). Both at epoch 0.
  const Eigen::Vector3d pa = p0, pb = p0 + Eigen::Vector3d(0.010, -0.020, 0.005);
  std::vector<fused_fix> all;
  for (const auto& o :
       {tf.add(make("a", 0.0, pa, 0.01)), tf.add(make("b", 0.0, pb, 0.02)), tf.flush(at(1.0))})
    for (const auto& f : o.fixes) all.push_back(f);
  // The first station's fix goes out at once (no other is known); b's at the same epoch follows.
  ASSERT_EQ(all.size(), 2u);
  const auto& last = all.back();
  // Weighted mean: w_a = (1/1e-4) / (1/1e-4 + 1/4e-4) = 0.8, w_b = 0.2; variance 0.8e-4.
  const Eigen::Vector3d expected = 0.8 * pa + 0.2 * pb;
  EXPECT_NEAR(last.position.x(), expected.x(), 1e-9);
  EXPECT_NEAR(last.position.y(), expected.y(), 1e-9);
  EXPECT_NEAR(last.position.z(), expected.z(), 1e-9);
  EXPECT_NEAR(last.covariance(0, 0), 0.8e-4, 1e-12);
  EXPECT_EQ(last.stations, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(tf.counters().taken, 2u);
}

TEST(Fusion, FixesAreUsedInEpochOrderWhateverOrderTheyCome) {
  target_fusion tf("shearer-1");
  std::vector<double> released;
  const auto keep = [&](const fusion_output& o) {
    for (const auto& f : o.fixes)
      released.push_back(std::chrono::duration<double>(f.t - t0).count());
  };
  // Both stations known first.
  keep(tf.add(make("a", 0.00, p0, 0.002)));
  keep(tf.add(make("b", 0.01, p0, 0.002)));
  // a runs ahead: its fixes wait for b (inside the reorder window of 0.3 s).
  keep(tf.add(make("a", 0.10, p0, 0.002)));
  keep(tf.add(make("a", 0.20, p0, 0.002)));
  EXPECT_EQ(released.size(), 2u) << "a's 0.10 and 0.20 wait for b";
  keep(tf.add(make("b", 0.15, p0, 0.002)));  // releases a's 0.10, then its own 0.15
  keep(tf.add(make("b", 0.25, p0, 0.002)));  // releases a's 0.20 and its own
  keep(tf.flush(at(10.0)));
  EXPECT_EQ(released, (std::vector<double>{0.0, 0.01, 0.10, 0.15, 0.20, 0.25}));
  EXPECT_EQ(tf.counters().late, 0u);
  // A fix older than one already used is late.
  tf.add(make("b", 0.22, p0, 0.002));
  EXPECT_EQ(tf.counters().late, 1u);
}

TEST(Fusion, AStationThatFallsSilentNoLongerHoldsTheTrackBack) {
  fusion_params p;
  p.station_timeout = 2.0;
  target_fusion tf("shearer-1", p);
  tf.add(make("a", 0.0, p0, 0.002));
  tf.add(make("b", 0.0, p0, 0.002));
  std::vector<fused_fix> fixes;
  // b is silent from here: a's fixes wait for it (up to the window) while it counts, then go
  // straight through once it has been silent for longer than the timeout.
  for (int k = 1; k <= 40; ++k) {
    auto out = tf.add(make("a", 0.1 * k, p0, 0.002));
    for (auto& f : out.fixes) fixes.push_back(f);
  }
  ASSERT_FALSE(fixes.empty());
  const auto& last = fixes.back();
  EXPECT_NEAR(std::chrono::duration<double>(last.t - t0).count(), 4.0, 1e-9)
      << "a's newest fix goes out at once";
  EXPECT_EQ(last.stations, (std::vector<std::string>{"a"}));
  // While b still counted, a's fixes came out one window late, never out of order.
  for (std::size_t i = 1; i < fixes.size(); ++i) EXPECT_LT(fixes[i - 1].t, fixes[i].t);
  // b comes back and contributes again.
  auto out = tf.add(make("b", 4.05, p0, 0.002));
  out = tf.flush(at(5.0));
  ASSERT_FALSE(out.fixes.empty());
  EXPECT_EQ(out.fixes.back().stations, (std::vector<std::string>{"a", "b"}));
}

TEST(Fusion, AGapLongerThanTheLimitStartsTheTrackAgain) {
  fusion_params p;
  p.max_gap = 10.0;
  target_fusion tf("shearer-1", p);
  tf.add(make("a", 0.0, p0, 0.002));
  tf.add(make("a", 0.1, p0, 0.002));
  tf.flush(at(1.0));
  EXPECT_EQ(tf.counters().restarts, 0u);
  // 30 m away 20 s later: no gate refusal, a new track.
  auto out = tf.add(make("a", 20.1, p0 + Eigen::Vector3d(30.0, 0.0, 0.0), 0.002));
  EXPECT_EQ(tf.counters().restarts, 1u);
  ASSERT_EQ(out.fixes.size(), 1u);
  EXPECT_NEAR(out.fixes[0].position.x(), p0.x() + 30.0, 1e-9);
  EXPECT_EQ(tf.counters().rejected, 0u);
}

TEST(Fusion, InvalidCovarianceIsRefused) {
  target_fusion tf("shearer-1");
  auto f = make("a", 0.0, p0, 0.0);
  tf.add(f);
  f.covariance = Eigen::Matrix3d::Identity() * std::nan("");
  tf.add(f);
  EXPECT_EQ(tf.counters().invalid, 2u);
  EXPECT_TRUE(tf.flush(at(1.0)).fixes.empty());
}

// A target moving at 0.25 m/s along the face, seen by two stations at 10 Hz each with 2 mm noise
// per axis, interleaved: the fused track's error (RMSE over the last 50 s) is under a single
// fix's (2 mm per axis, 3.5 mm in 3D).
TEST(Fusion, TwoStationsTrackAMovingTargetBetterThanOneFix) {
  target_fusion tf("shearer-1");
  std::mt19937_64 rng(20261220);
  std::normal_distribution<double> noise(0.0, 0.002);
  const Eigen::Vector3d v{0.25 * std::cos(0.5), 0.25 * std::sin(0.5), 0.0};
  double sum2 = 0.0;
  std::size_t n = 0;
  const auto score = [&](const fusion_output& o) {
    for (const auto& f : o.fixes) {
      const double t = std::chrono::duration<double>(f.t - t0).count();
      if (t < 10.0) continue;
      sum2 += (f.position - (p0 + v * t)).squaredNorm();
      ++n;
    }
  };
  for (int k = 0; k < 600; ++k) {
    const double ta = 0.1 * k, tb = 0.1 * k + 0.05;
    const auto truth = [&](double t) {
      return Eigen::Vector3d(p0 + v * t);
    };
    score(tf.add(
        make("a", ta, truth(ta) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)), 0.002)));
    score(tf.add(
        make("b", tb, truth(tb) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)), 0.002)));
  }
  score(tf.flush(at(100.0)));
  ASSERT_GT(n, 900u);
  const double rmse = std::sqrt(sum2 / static_cast<double>(n));
  EXPECT_LT(rmse, 0.002 * std::sqrt(3.0)) << rmse;
  EXPECT_EQ(tf.counters().rejected, 0u);
}

TEST(Fusion, AStationWhoseSetUpMovedRaisesTheConsistencyAlertNamingThePair) {
  target_fusion tf("shearer-1");
  std::vector<alert_change> alerts;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.1 * k;
    // From 5 s on, b's fixes are 6 cm off (its support moved and it has not set up again).
    const Eigen::Vector3d offset =
        t >= 5.0 ? Eigen::Vector3d(0.06, 0.0, 0.0) : Eigen::Vector3d::Zero().eval();
    for (const auto& o :
         {tf.add(make("a", t, p0, 0.002)), tf.add(make("b", t + 0.02, p0 + offset, 0.002))})
      for (const auto& a : o.alerts) alerts.push_back(a);
  }
  ASSERT_EQ(alerts.size(), 1u);
  EXPECT_TRUE(alerts[0].raised);
  EXPECT_EQ(alerts[0].target, "shearer-1");
  EXPECT_EQ(alerts[0].station_a, "a");
  EXPECT_EQ(alerts[0].station_b, "b");
  EXPECT_NEAR(alerts[0].distance, 0.06, 0.01);
  EXPECT_GT(alerts[0].chi2, 16.27);
}

TEST(Fusion, OnlyMeasuredAcceptedFixesFeedTheTrack) {
  fix f;
  EXPECT_TRUE(usable(f));
  for (const auto q : {quality_kalman_rejected, quality_predicted, quality_stale_setup}) {
    f.quality = q;
    EXPECT_FALSE(usable(f)) << q;
  }
  f.quality = quality_rc_warning;
  EXPECT_TRUE(usable(f));
  f.station = "rts-1";
  f.measured_at = at(1.5);
  f.position = {1.0, 2.0, 3.0};
  f.covariance = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const auto s = station_fix_of(f);
  EXPECT_EQ(s.t, at(1.5));
  EXPECT_EQ(s.position, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(s.covariance(1, 2), 6.0);
  EXPECT_EQ(s.covariance(2, 0), 7.0);
}

}  // namespace
}  // namespace gyrorts::service::fusion

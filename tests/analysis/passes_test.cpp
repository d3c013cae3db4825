// passes_test.cpp: a shuttling shearer on a bent face: passes split at the reversals (not at stops,
// jitter or short excursions), and the straightness profile against one computed here.
#include "service/analysis/passes.hpp"
#include "tests/analysis/synthetic_tracks.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace gyrorts::testing {
namespace {

service::line_2d face_line(const face_geometry& f) {
  return {f.origin.northing, f.origin.easting, f.azimuth};
}

double seconds_between(service::clock::time_point a, service::clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Out 0.05 -> 99.95 m, back, out again, a fix every 0.1 m (0.2 m/s at 2 Hz): three passes of 1000
// fixes, 10 per metre of face, symmetric about the middle so the best-fit line is the face line.
TEST(Passes, StraightnessPerMetreOfFace) {
  track_builder b;
  b.run(0.05, 99.95, 0.1);
  b.run(99.85, 0.05, 0.1);
  b.run(0.15, 99.95, 0.1);
  ASSERT_EQ(b.fixes.size(), 2998u);
  service::pass_options o;
  o.face = face_line(b.face);
  const auto passes = service::split_passes(b.fixes, o);
  ASSERT_EQ(passes.size(), 3u);

  // The expected profile: per metre j, the mean of the offsets of the 10 fixes in [j, j+1).
  std::vector<double> mean(100, 0.0), chain(100, 0.0);
  for (int k = 0; k < 1000; ++k) {
    const double c = 0.05 + 0.1 * k;
    const auto j = static_cast<std::size_t>(k / 10);
    mean[j] += b.face.offset(c) / 10.0;
    chain[j] += c / 10.0;
  }
  double max_dev = 0.0, sum_sq = 0.0;
  for (const double m : mean) {
    max_dev = std::max(max_dev, std::abs(m));
    sum_sq += m * m;
  }
  const double rms_dev = std::sqrt(sum_sq / 100.0);

  const std::array<std::size_t, 4> ends{0, 999, 1998, 2997};
  for (std::size_t p = 0; p < 3; ++p) {
    SCOPED_TRACE("pass " + std::to_string(p));
    const auto& pass = passes[p];
    const int direction = p == 1 ? -1 : 1;
    EXPECT_EQ(pass.index, p);
    EXPECT_EQ(pass.first, ends[p]);
    EXPECT_EQ(pass.last, ends[p + 1]);
    EXPECT_EQ(pass.n, 1000u);
    EXPECT_EQ(pass.start, b.fixes[ends[p]].measured_at);
    EXPECT_EQ(pass.end, b.fixes[ends[p + 1]].measured_at);
    EXPECT_DOUBLE_EQ(pass.duration_s, 999 * 0.5);
    EXPECT_EQ(pass.direction, direction);
    EXPECT_NEAR(pass.length, 99.9, 1e-8);
    EXPECT_NEAR(pass.mean_speed, 99.9 / 499.5, 1e-10);
    // The line heads the way the shearer went and lies on the face line.
    const double want_azimuth = b.face.azimuth + (direction < 0 ? std::numbers::pi : 0.0);
    EXPECT_NEAR(pass.line.azimuth, want_azimuth, 1e-9);
    EXPECT_NEAR(
        service::offset_from(face_line(b.face), {pass.line.northing, pass.line.easting, 0.0}), 0.0,
        1e-8);
    ASSERT_EQ(pass.profile.size(), 100u);
    for (std::size_t j = 0; j < 100; ++j) {
      EXPECT_NEAR(pass.profile[j].chainage, chain[j], 1e-8) << j;
      // Offsets are to the right of the direction of travel: mirrored on the way back.
      EXPECT_NEAR(pass.profile[j].offset, direction * mean[j], 1e-8) << j;
      EXPECT_EQ(pass.profile[j].n, 10u);
    }
    EXPECT_NEAR(pass.max_deviation, max_dev, 1e-8);
    EXPECT_NEAR(pass.rms_deviation, rms_dev, 1e-8);
  }
  // The bend was 5 cm: the per-metre averaging keeps nearly all of it.
  EXPECT_GT(max_dev, 0.0499);
  const auto j = service::to_json(passes[1]);
  EXPECT_EQ(j["direction"], -1);
  EXPECT_EQ(j["profile"].size(), 100u);
  EXPECT_EQ(j["n"], 1000);
  EXPECT_FALSE(service::to_json(passes[1], false).contains("profile"));
}

// Stops with jitter at both ends, a 3 m excursion back and forth in the middle of a pass, an
// outlier the Kalman gate rejected, and a 6 m partial pass at the end.
struct messy_track {
  track_builder b;
  std::size_t end_out = 0, end_dwell_far = 0, end_back = 0, end_dwell_near = 0, end_out2 = 0;
  messy_track() {
    b.run(0.0, 100.0, 0.1);
    for (int k = 0; k < 20; ++k) b.add(100.0 + 0.35 * std::sin(1.7 * k + 0.3));
    end_dwell_far = b.fixes.size();
    b.run(99.9, 60.0, 0.1);
    b.run(60.1, 63.0, 0.1);
    b.run(62.9, 40.0, 0.1);
    b.add(40.0, service::quality_kalman_rejected, b.face.at(40.0, 30.0));
    b.run(39.9, 0.0, 0.1);
    for (int k = 0; k < 20; ++k) b.add(0.35 * std::sin(2.3 * k + 1.1));
    end_dwell_near = b.fixes.size();
    b.run(0.1, 100.0, 0.1);
    end_out2 = b.fixes.size();
    b.run(99.9, 94.0, 0.1);
  }
  std::size_t argmax(std::size_t from, std::size_t to) const {
    return static_cast<std::size_t>(std::max_element(b.chainage.begin() + static_cast<long>(from),
                                                     b.chainage.begin() + static_cast<long>(to)) -
                                    b.chainage.begin());
  }
  std::size_t argmin(std::size_t from, std::size_t to) const {
    return static_cast<std::size_t>(std::min_element(b.chainage.begin() + static_cast<long>(from),
                                                     b.chainage.begin() + static_cast<long>(to)) -
                                    b.chainage.begin());
  }
};

void expect_three_passes(const messy_track& m, const std::vector<service::shearer_pass>& passes) {
  ASSERT_EQ(passes.size(), 3u);
  const std::size_t far = m.argmax(0, m.end_dwell_far);
  const std::size_t near = m.argmin(m.end_dwell_far, m.end_dwell_near);
  const std::size_t last = m.argmax(m.end_dwell_near, m.b.fixes.size());
  const std::array<std::size_t, 4> ends{0, far, near, last};
  for (std::size_t p = 0; p < 3; ++p) {
    SCOPED_TRACE("pass " + std::to_string(p));
    EXPECT_EQ(passes[p].first, ends[p]);
    EXPECT_EQ(passes[p].last, ends[p + 1]);
    const double length = std::abs(m.b.chainage[ends[p + 1]] - m.b.chainage[ends[p]]);
    EXPECT_NEAR(passes[p].length, length, 1e-6);
    const double duration =
        seconds_between(m.b.fixes[ends[p]].measured_at, m.b.fixes[ends[p + 1]].measured_at);
    EXPECT_DOUBLE_EQ(passes[p].duration_s, duration);
    EXPECT_NEAR(passes[p].mean_speed, length / duration, 1e-9);
    // The rejected outlier (30 m off the face) is not used: the deviation stays at the bend.
    EXPECT_LT(passes[p].max_deviation, 0.06);
  }
  EXPECT_EQ(passes[1].n, ends[2] - ends[1]);  // one fix (the outlier) left out
  EXPECT_EQ(passes[0].direction, 1);
  EXPECT_EQ(passes[1].direction, -1);
  EXPECT_EQ(passes[2].direction, 1);
}

TEST(Passes, SplitAtReversalsNotAtStopsOrShortExcursions) {
  const messy_track m;
  service::pass_options o;
  o.face = face_line(m.b.face);
  expect_three_passes(m, service::split_passes(m.b.fixes, o));
}

TEST(Passes, TheFaceDirectionDefaultsToTheTracksBestFitLine) {
  const messy_track m;
  expect_three_passes(m, service::split_passes(m.b.fixes));
}

TEST(Passes, AShorterMinimumLengthSplitsAtTheExcursionToo) {
  const messy_track m;
  service::pass_options o;
  o.face = face_line(m.b.face);
  o.min_length = 2.0;
  const auto passes = service::split_passes(m.b.fixes, o);
  // 0 -> 100, 100 -> 60, 60 -> 63, 63 -> 0, 0 -> 100, 100 -> 94.
  ASSERT_EQ(passes.size(), 6u);
  const std::array<double, 6> lengths{100.0, 40.0, 3.0, 63.0, 100.0, 6.0};
  for (std::size_t p = 0; p < 6; ++p) {
    const double tolerance = (p == 0 || p == 1 || p == 3 || p == 4) ? 0.36 : 1e-6;
    EXPECT_NEAR(passes[p].length, lengths[p], tolerance) << p;
  }
}

TEST(Passes, AStaticTargetHasNone) {
  track_builder b;
  for (int k = 0; k < 300; ++k) b.add(50.0 + 0.001 * std::sin(k));
  EXPECT_TRUE(service::split_passes(b.fixes).empty());
  EXPECT_TRUE(service::split_passes({}).empty());
}

TEST(Passes, RefusesATrackOutOfOrderAndBadOptions) {
  track_builder b;
  b.run(0.0, 20.0, 1.0);
  std::swap(b.fixes[3], b.fixes[4]);
  EXPECT_THROW(service::split_passes(b.fixes), std::invalid_argument);
  service::pass_options o;
  o.min_length = 0.0;
  EXPECT_THROW(service::split_passes({}, o), std::invalid_argument);
}

TEST(Passes, TotalLeastSquaresLine) {
  // Points on a line at 120 deg with offsets +-d alternating: TLS recovers the line exactly.
  const double az = 120.0 * std::numbers::pi / 180.0;
  std::vector<geo::grid_point> pts;
  for (int k = 0; k < 11; ++k) {
    const double c = k - 5.0, o = (k % 2 ? 0.2 : -0.2) * (k == 5 ? 0.0 : 1.0);
    pts.push_back({100.0 + c * std::cos(az) - o * std::sin(az),
                   200.0 + c * std::sin(az) + o * std::cos(az), 0.0});
  }
  // Symmetric pairs (k, 10 - k) have opposite c and, being of equal parity, equal o.
  const auto line = service::fit_line_tls(pts);
  EXPECT_NEAR(line.azimuth, az, 1e-12);
  EXPECT_THROW(service::fit_line_tls(std::vector<geo::grid_point>(3, pts[0])),
               std::invalid_argument);
}

}  // namespace
}  // namespace gyrorts::testing

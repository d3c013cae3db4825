// reductions_test.cpp: slope to horizontal, trigonometric levelling, grid reduction and inverse.
#include "geo/reductions.hpp"
#include "geo/angles.hpp"
#include "geo/crs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gyrorts::geo {
namespace {

TEST(Reductions, HorizontalDistanceAndPlainLevelling) {
  reduction_params no_curvature;
  no_curvature.refraction_k = 1.0;
  EXPECT_NEAR(horizontal_distance(100.0, deg_to_rad(60.0)), 100.0 * std::sqrt(3.0) / 2.0, 1e-12);
  // Zenith 60 deg: looking up 30 deg, dh = 50 m, plus i - r.
  EXPECT_NEAR(height_difference(100.0, deg_to_rad(60.0), 1.5, 2.0, no_curvature), 49.5, 1e-12);
  // Face II (v > pi) reads the same line with the sign of sin v reversed.
  EXPECT_LT(horizontal_distance(100.0, two_pi - deg_to_rad(60.0)), 0.0);
}

TEST(Reductions, CurvatureAndRefractionIs07mmAt100m) {
  // docs/method.md, "Reducing a sight": (1 - k) d^2 / (2R) = 0.87 * 100^2 / (2 * 6371000) = 0.683
  // mm at 100 m.
  const reduction_params params;
  const double dh = height_difference(100.0, pi / 2.0, 0.0, 0.0, params);
  // 1e-13: s cos(pi/2) is 6e-15 m, not 0.
  EXPECT_NEAR(dh, 0.87 * 10000.0 / (2.0 * 6371000.0), 1e-13);
  EXPECT_NEAR(dh * 1000.0, 0.7, 0.02);
  reduction_params k0 = params;
  k0.refraction_k = 0.0;
  EXPECT_NEAR(height_difference(100.0, pi / 2.0, 0.0, 0.0, k0), 10000.0 / (2.0 * 6371000.0), 1e-13);
}

TEST(Reductions, GridDistanceScaleAndHeight) {
  // 1.5 deg from the central meridian the point scale is about 1 + 2e-4 (docs/method.md, "Where the
  // product goes beyond the paper")...
  const crs zone = crs::cgcs2000_zone(35.0, 121.5);
  const double k = zone.factors(35.0, 121.5).scale_factor;
  EXPECT_NEAR(k - 1.0, 2e-4, 0.5e-4);
  reduction_params params;
  params.grid_scale = k;
  EXPECT_NEAR(grid_distance(100.0, params), 100.0 * k, 1e-12);
  // ... and a mine 500 m below the ellipsoid lengthens distances by 500/R = 7.8e-5.
  params.grid_scale = 1.0;
  params.mean_height = -500.0;
  EXPECT_NEAR(grid_distance(100.0, params) / 100.0 - 1.0, 500.0 / (6371000.0 - 500.0), 1e-15);
  EXPECT_NEAR(grid_reduction_factor(params), 6371000.0 / 6370500.0, 1e-15);
}

TEST(Reductions, SlopeAndZenithFromGridInvertsTheForwardReductions) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> dist(1.0, 800.0);
  std::uniform_real_distribution<double> height(-60.0, 60.0);
  std::uniform_real_distribution<double> small(0.0, 2.0);
  reduction_params params;
  params.mean_height = -420.0;
  params.grid_scale = 1.00017;
  for (int i = 0; i < 1000; ++i) {
    const double g = dist(rng);
    const double dh = height(rng);
    const double inst = small(rng);
    const double refl = small(rng);
    const slope_zenith sz = slope_and_zenith_from_grid(g, dh, inst, refl, params);
    EXPECT_GT(sz.zenith, 0.0);
    EXPECT_LT(sz.zenith, pi);
    EXPECT_NEAR(grid_distance(horizontal_distance(sz.slope, sz.zenith), params), g, 1e-12 * g);
    EXPECT_NEAR(height_difference(sz.slope, sz.zenith, inst, refl, params), dh, 1e-11);
  }
}

}  // namespace
}  // namespace gyrorts::geo

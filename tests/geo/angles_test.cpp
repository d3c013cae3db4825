// angles_test.cpp: unit tests of angle conversions and normalisation.
#include "geo/angles.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gyrorts::geo {
namespace {

TEST(Angles, DegreesRoundTrip) {
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), pi);
  EXPECT_DOUBLE_EQ(rad_to_deg(pi / 2.0), 90.0);
  EXPECT_NEAR(rad_to_deg(deg_to_rad(123.456789)), 123.456789, 1e-12);
}

TEST(Angles, GonAndArcseconds) {
  EXPECT_DOUBLE_EQ(gon_to_rad(400.0), two_pi);
  EXPECT_NEAR(rad_to_gon(pi / 4.0), 50.0, 1e-12);
  // 1 rad = 206264.806247..." (180*3600/pi, computed independently).
  EXPECT_NEAR(rad_to_arcsec(1.0), 206264.80624709636, 1e-8);
  EXPECT_NEAR(arcsec_to_rad(90.0), 90.0 / 206264.80624709636, 1e-18);
}

TEST(Angles, DmsRoundTrip) {
  const dms value{false, 47, 19, 11.4};
  const double rad = dms_to_rad(value);
  EXPECT_NEAR(rad_to_deg(rad), 47.0 + 19.0 / 60.0 + 11.4 / 3600.0, 1e-12);
  const dms back = rad_to_dms(rad);
  EXPECT_EQ(back.degrees, 47);
  EXPECT_EQ(back.minutes, 19);
  EXPECT_NEAR(back.seconds, 11.4, 1e-8);
  EXPECT_NEAR(dms_to_rad({true, 0, 0, 30.0}), -arcsec_to_rad(30.0), 1e-18);
}

TEST(Angles, FormatDmsCarriesRoundingUp) {
  EXPECT_EQ(format_dms(deg_to_rad(12.5)), "12°30'00.000\"");
  // 0°59'59.9996" rounds to 1°00'00.000", not 0°59'60.000".
  EXPECT_EQ(format_dms(arcsec_to_rad(3599.9996)), "1°00'00.000\"");
  EXPECT_EQ(format_dms(-arcsec_to_rad(55.5187), 4), "-0°00'55.5187\"");
}

TEST(Angles, NormalizeTo2Pi) {
  EXPECT_DOUBLE_EQ(normalize_2pi(-pi / 2.0), 1.5 * pi);
  EXPECT_DOUBLE_EQ(normalize_2pi(5.0 * pi), pi);
  EXPECT_EQ(normalize_2pi(two_pi), 0.0);
  const double tiny = -1e-18;
  const double n = normalize_2pi(tiny);
  EXPECT_GE(n, 0.0);
  EXPECT_LT(n, two_pi);
}

TEST(Angles, DifferenceAcrossZero) {
  // 359.9° to 0.1° is +0.2°, the short way round.
  EXPECT_NEAR(rad_to_deg(angle_difference(deg_to_rad(0.1), deg_to_rad(359.9))), 0.2, 1e-9);
  EXPECT_NEAR(rad_to_deg(angle_difference(deg_to_rad(359.9), deg_to_rad(0.1))), -0.2, 1e-9);
  EXPECT_NEAR(angle_difference(1.0, 1.0), 0.0, 0.0);
  EXPECT_LT(angle_difference(pi, 0.0), pi);
}

TEST(Angles, NormalizeToPlusMinusPi) {
  EXPECT_DOUBLE_EQ(normalize_pi(1.5 * pi), -0.5 * pi);
  EXPECT_DOUBLE_EQ(normalize_pi(-1.5 * pi), 0.5 * pi);
  EXPECT_DOUBLE_EQ(normalize_pi(pi), -pi);  // [-pi, pi): +pi maps to -pi
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double n = normalize_pi(a);
    EXPECT_GE(n, -pi);
    EXPECT_LT(n, pi);
    // The same direction: an integer number of turns apart.
    const double turns = (a - n) / two_pi;
    EXPECT_NEAR(turns, std::round(turns), 1e-12);
  }
}

TEST(Angles, NegativeDmsAndGonRoundTrip) {
  const double rad = -dms_to_rad({false, 12, 34, 56.789});
  const dms back = rad_to_dms(rad);
  EXPECT_TRUE(back.negative);
  EXPECT_EQ(back.degrees, 12);
  EXPECT_EQ(back.minutes, 34);
  EXPECT_NEAR(back.seconds, 56.789, 1e-8);
  // 1 gon = 0.9 deg = 3240".
  EXPECT_NEAR(rad_to_arcsec(gon_to_rad(1.0)), 3240.0, 1e-9);
  EXPECT_NEAR(rad_to_gon(gon_to_rad(399.9999)), 399.9999, 1e-10);
}

}  // namespace
}  // namespace gyrorts::geo

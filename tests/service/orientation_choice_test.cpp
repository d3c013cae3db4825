// orientation_choice_test.cpp: the gyro or the control points for a set-up, rule by rule.
#include "service/station/orientation_choice.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace gyrorts::service {
namespace {

using by = orientation_by;

// A station with a gyro and two control points, set up once already by a north seek an hour ago,
// with the default resetup block: the fast case.
orientation_inputs after_first() {
  orientation_inputs in;
  in.gyro = true;
  in.control_points = 2;
  in.north_seek_since_start = true;
  in.hours_since_north_seek = 1.0;
  return in;
}
template <class F>
orientation_inputs after_first(F&& set) {
  auto in = after_first();
  set(in);
  return in;
}

struct row {
  std::string what;
  orientation_inputs in;
  by expected;
  std::string reason_has;  // a part of the reason that says why
};

TEST(OrientationChoice, EachRuleOfTheDocumentedOrder) {
  const std::vector<row> table{
      {"re-set-up with two control points", after_first(), by::control_points, "no north seek"},
      {"no gyro", after_first([](auto& i) { i.gyro = false; }), by::control_points, "no gyro"},
      {"no gyro, even on its first set-up", after_first([](auto& i) {
         i.gyro = false;
         i.north_seek_since_start = false;
         i.hours_since_north_seek.reset();
       }),
       by::control_points, "no gyro"},
      {"one control point", after_first([](auto& i) { i.control_points = 1; }), by::gyro,
       "one control point"},
      {"north_seek always", after_first([](auto& i) { i.policy.north_seek = "always"; }), by::gyro,
       "\"always\""},
      {"first set-up since the start", after_first([](auto& i) {
         i.north_seek_since_start = false;
         i.hours_since_north_seek.reset();
       }),
       by::gyro, "first set-up"},
      {"the control points did not suffice",
       after_first([](auto& i) { i.control_points_failed = true; }), by::gyro, "did not suffice"},
      {"many control points", after_first([](auto& i) { i.control_points = 6; }),
       by::control_points, "6 control points"},
  };
  for (const auto& r : table) {
    const auto c = choose_orientation(r.in);
    EXPECT_EQ(c.by, r.expected) << r.what;
    EXPECT_NE(c.reason.find(r.reason_has), std::string::npos) << r.what << ": " << c.reason;
  }
}

// gyro_check_every_setups = N: one set-up in N runs the gyro, so after a north seek N - 1 run
// without it. With N = 4 and a north seek at set-up 1: set-ups 2, 3, 4 without, 5 with.
TEST(OrientationChoice, TheCheckEveryNthSetUp) {
  std::vector<by> sequence;
  auto in = after_first([](auto& i) { i.policy.gyro_check_every_setups = 4; });
  in.setups_without_gyro = 0;  // set-up 1 ran the gyro
  for (int setup = 2; setup <= 9; ++setup) {
    const auto c = choose_orientation(in);
    sequence.push_back(c.by);
    if (c.by == by::gyro) {
      EXPECT_NE(c.reason.find("every 4 set-ups"), std::string::npos) << c.reason;
      in.setups_without_gyro = 0;
    } else {
      ++in.setups_without_gyro;
    }
  }
  const std::vector<by> expected{
      by::control_points, by::control_points, by::control_points, by::gyro,
      by::control_points, by::control_points, by::control_points, by::gyro};
  EXPECT_EQ(sequence, expected);
  // N = 1: every set-up runs the gyro, like "always".
  EXPECT_EQ(
      choose_orientation(after_first([](auto& i) { i.policy.gyro_check_every_setups = 1; })).by,
      by::gyro);
  // 0: no check by count, however many set-ups went without the gyro.
  EXPECT_EQ(choose_orientation(after_first([](auto& i) { i.setups_without_gyro = 100000; })).by,
            by::control_points);
}

TEST(OrientationChoice, TheCheckAfterSoManyHours) {
  auto in = after_first([](auto& i) { i.policy.gyro_check_every_hours = 8.0; });
  in.hours_since_north_seek = 7.9;
  EXPECT_EQ(choose_orientation(in).by, by::control_points);
  in.hours_since_north_seek = 8.0;
  const auto c = choose_orientation(in);
  EXPECT_EQ(c.by, by::gyro);
  EXPECT_NE(c.reason.find("every 8 h"), std::string::npos) << c.reason;
  // 0: no check by time, however long ago.
  in.policy.gyro_check_every_hours = 0.0;
  in.hours_since_north_seek = 1e6;
  EXPECT_EQ(choose_orientation(in).by, by::control_points);
}

// The order: "always" and the first set-up come before the fallback and the schedule, and a
// station without a gyro never gets one, whatever the block says.
TEST(OrientationChoice, NoGyroIgnoresTheBlockAndTheFirstRulesWin) {
  auto in = after_first([](auto& i) {
    i.gyro = false;
    i.policy.north_seek = "always";
    i.policy.gyro_check_every_setups = 1;
    i.control_points_failed = true;
  });
  EXPECT_EQ(choose_orientation(in).by, by::control_points);
  in.gyro = true;
  EXPECT_NE(choose_orientation(in).reason.find("\"always\""), std::string::npos);
  in.policy.north_seek = "when_needed";
  in.north_seek_since_start = false;
  EXPECT_NE(choose_orientation(in).reason.find("first set-up"), std::string::npos);
}

}  // namespace
}  // namespace gyrorts::service

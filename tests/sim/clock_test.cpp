// clock_test.cpp: ISO 8601 with microseconds, zones, and the monotonic time base.
#include "drivers/sim/sim_clock.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace gyrorts::sim {
namespace {

using std::chrono::microseconds;

utc_time from_date(int y, unsigned m, unsigned d) {
  return std::chrono::sys_days{std::chrono::year{y} / std::chrono::month{m} / std::chrono::day{d}};
}

TEST(Clock, FormatsUtcWithMicroseconds) {
  const utc_time t = from_date(2026, 3, 1) + std::chrono::hours(8) + std::chrono::minutes(15) +
                     std::chrono::seconds(2) + microseconds(123456);
  EXPECT_EQ(format_iso8601(t), "2026-03-01T08:15:02.123456Z");
  EXPECT_EQ(format_iso8601(from_date(2024, 2, 29)), "2024-02-29T00:00:00.000000Z");
}

TEST(Clock, ParsesZonesAndFractions) {
  const utc_time t = from_date(2026, 3, 1) + std::chrono::hours(8) + microseconds(500000);
  EXPECT_EQ(parse_iso8601("2026-03-01T08:00:00.5Z"), t);
  EXPECT_EQ(parse_iso8601("2026-03-01T16:00:00.500000+08:00"), t);
  EXPECT_EQ(parse_iso8601("2026-03-01T07:30:00.5-00:30"), t);
  EXPECT_EQ(parse_iso8601("2026-03-01 08:00:00.5000009Z"), t);  // beyond us: truncated
  EXPECT_EQ(parse_iso8601(format_iso8601(t)), t);
}

TEST(Clock, RejectsAmbiguousOrInvalidTimes) {
  EXPECT_FALSE(parse_iso8601("2026-03-01T08:00:00"));  // no zone
  EXPECT_FALSE(parse_iso8601("2026-02-30T08:00:00Z"));
  EXPECT_FALSE(parse_iso8601("2026-03-01T24:00:00Z"));
  EXPECT_FALSE(parse_iso8601("2026-03-01T08:00:00.Z"));
  EXPECT_FALSE(parse_iso8601("2026-03-01T08:00:00Zjunk"));
  EXPECT_FALSE(parse_iso8601("yesterday"));
  EXPECT_FALSE(parse_iso8601(""));
}

TEST(Clock, TimeBaseIsMonotonicAndMapsToUtc) {
  const utc_time boot = from_date(2026, 1, 1);
  const time_base clock(boot);
  const sim_time a = clock.now();
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const sim_time b = clock.now();
  EXPECT_GT(b, a);
  EXPECT_EQ(clock.to_utc(b) - clock.to_utc(a), b - a);
  EXPECT_EQ(clock.from_utc(clock.to_utc(b)), b);
  EXPECT_EQ(clock.to_utc(sim_time{0}), boot);
}

}  // namespace
}  // namespace gyrorts::sim

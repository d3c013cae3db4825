// time_mapper_test.cpp: instrument milliseconds mapped to UTC by the sliding minimum offset.
#include "drivers/geocom/time_mapper.hpp"

#include <gtest/gtest.h>

namespace gyrorts::geocom {
namespace {

using namespace std::chrono_literals;
using tp = drivers::clock::time_point;

const tp base = tp(std::chrono::seconds(1'700'000'000));

TEST(TimeMapper, FirstReplyMapsToReceiptMinusLatency) {
  time_mapper m(5ms);
  EXPECT_FALSE(m.offset());
  EXPECT_EQ(m.map(10'000ms, base), base - 5ms);
  EXPECT_EQ(m.without_instrument_time(base), base - 5ms);
}

TEST(TimeMapper, TracksTheSmallestDelay) {
  time_mapper m(0ms);
  // Instrument epoch t at UTC base + t + 100 ms: offset 100 ms; delays 30, 10 and 50 ms.
  m.map(1'000ms, base + 1'130ms);
  m.map(2'000ms, base + 2'110ms);
  const tp third = m.map(3'000ms, base + 3'150ms);
  EXPECT_EQ(*m.offset(),
            std::chrono::duration_cast<drivers::clock::duration>(base.time_since_epoch() + 110ms));
  EXPECT_EQ(third, base + 3'110ms);  // the 50 ms reply is placed with the 10 ms delay's offset
  // An old measurement (distance from 800 ms before the reply) keeps its own epoch.
  EXPECT_EQ(m.map(3'200ms, base + 4'050ms), base + 3'310ms);
}

TEST(TimeMapper, EachReplyKindWithItsOwnLatency) {
  // Offset 100 ms. Single measurements reach the client 20 ms after their epoch; in tracking the
  // distance is taken 15 ms before the angles, so its replies come 35 ms after its epoch.
  time_mapper m(20ms);
  EXPECT_EQ(m.map(1'000ms, base + 1'120ms), base + 1'100ms);
  EXPECT_EQ(m.map(2'000ms, base + 2'135ms, 35ms), base + 2'100ms);
  EXPECT_EQ(m.map(3'000ms, base + 3'135ms, 35ms), base + 3'100ms);
  // With one latency for both kinds the tracking replies alone would be placed 15 ms late.
  time_mapper one(20ms);
  EXPECT_EQ(one.map(2'000ms, base + 2'135ms), base + 2'115ms);
}

TEST(TimeMapper, WindowForgetsOldSamples) {
  time_mapper m(0ms, 2);
  m.map(0ms, base + 1ms);  // a lucky 1 ms sample
  m.map(1'000ms, base + 1'020ms);
  m.map(2'000ms, base + 2'020ms);  // the 1 ms sample leaves the window of two
  EXPECT_EQ(m.map(3'000ms, base + 3'040ms), base + 3'020ms);
}

TEST(TimeMapper, InstrumentClockGoingBackResets) {
  time_mapper m(0ms);
  m.map(500'000ms, base + 500'010ms);
  // Rebooted: its clock restarts near zero; the old offset would be 500 s off.
  EXPECT_EQ(m.map(1'000ms, base + 600'000ms), base + 600'000ms);
  EXPECT_EQ(m.samples(), 1u);
  EXPECT_EQ(m.restarts(), 1u);
  m.reset();  // a reconnect starts the window afresh but remembers the restart
  EXPECT_EQ(m.restarts(), 1u);
}

}  // namespace
}  // namespace gyrorts::geocom

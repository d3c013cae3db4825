// backoff_test.cpp: reconnection delays double up to their cap and start again after a success.
#include "drivers/mqtt/backoff.hpp"

#include <gtest/gtest.h>

namespace gyrorts::drivers::mqtt {
namespace {

using std::chrono::milliseconds;

TEST(Backoff, DoublesUpToTheCap) {
  backoff b(milliseconds(250), milliseconds(3000));
  EXPECT_EQ(b.next(), milliseconds(250));
  EXPECT_EQ(b.next(), milliseconds(500));
  EXPECT_EQ(b.next(), milliseconds(1000));
  EXPECT_EQ(b.next(), milliseconds(2000));
  EXPECT_EQ(b.next(), milliseconds(3000));
  EXPECT_EQ(b.next(), milliseconds(3000));
}

TEST(Backoff, ResetStartsFromTheFirstDelay) {
  backoff b(milliseconds(100), milliseconds(10000));
  b.next();
  b.next();
  b.next();
  b.reset();
  EXPECT_EQ(b.next(), milliseconds(100));
  EXPECT_EQ(b.next(), milliseconds(200));
}

TEST(Backoff, ACapBelowTheFirstDelayIsTheFirstDelay) {
  backoff b(milliseconds(500), milliseconds(100));
  EXPECT_EQ(b.next(), milliseconds(500));
  EXPECT_EQ(b.next(), milliseconds(500));
}

}  // namespace
}  // namespace gyrorts::drivers::mqtt

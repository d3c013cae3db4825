// poll_grid_test.cpp: tracking poll slots: on the station's own grid, late polls skip, ids spread.
#include "service/station/poll_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>

namespace gyrorts::service {
namespace {

using namespace std::chrono_literals;
using tp = poll_grid::clock::time_point;

TEST(PollGrid, PeriodIsTheRate) {
  EXPECT_EQ(poll_grid("face-1", 20.0).period(), 50ms);
  EXPECT_EQ(poll_grid("face-1", 4.0).period(), 250ms);
}

TEST(PollGrid, NextSlotIsOnTheStationsGridWithinOnePeriod) {
  const poll_grid grid("face-1", 20.0);
  ASSERT_GE(grid.phase(), 0ms);
  ASSERT_LT(grid.phase(), grid.period());
  for (const auto t : {tp(0ms), tp(1ms), tp(49ms), tp(12345678us), tp(987654321ns)}) {
    const tp next = grid.next_after(t);
    EXPECT_GT(next, t);
    EXPECT_LE(next - t, grid.period());
    EXPECT_EQ((next.time_since_epoch() - grid.phase()).count() % grid.period().count(), 0);
  }
}

TEST(PollGrid, NextAfterIsStrictlyAfter) {
  const poll_grid grid("face-1", 20.0);
  const tp slot = tp(1000 * grid.period() + grid.phase());
  EXPECT_EQ(grid.next_after(slot), slot + grid.period());
  EXPECT_EQ(grid.next_after(slot - 1ns), slot);
}

TEST(PollGrid, TheFirstPollWaitsForTheStationsSlot) {
  const poll_grid grid("face-1", 20.0);
  const tp slot = tp(1000 * grid.period() + grid.phase());
  const auto first = grid.next(std::nullopt, slot - 7ms);
  EXPECT_EQ(first.slot, slot);
  EXPECT_EQ(first.at, slot);
  EXPECT_EQ(grid.next(std::nullopt, slot).at, slot);  // exactly on it: at once
}

TEST(PollGrid, OnTimeAndSlightlyLatePollsKeepTheGrid) {
  const poll_grid grid("face-1", 20.0);
  const auto p = grid.period();
  const tp slot = tp(1000 * p + grid.phase());
  // The reply came before the next slot: wait for it.
  auto next = grid.next(slot, slot + p - 1ms);
  EXPECT_EQ(next.slot, slot + p);
  EXPECT_EQ(next.at, slot + p);
  // A quarter period late (the instrument held its reply for its own epoch): at once, and the
  // poll still stands for that slot, so the one after is back on the grid.
  next = grid.next(slot, slot + p + p / 4);
  EXPECT_EQ(next.slot, slot + p);
  EXPECT_EQ(next.at, slot + p + p / 4);
  EXPECT_EQ(grid.next(next.slot, next.at + 1ms).at, slot + 2 * p);
}

TEST(PollGrid, AStallSkipsToTheNextSlotOfItsOwnGrid) {
  const poll_grid grid("face-1", 20.0);
  const auto p = grid.period();
  const tp slot = tp(1000 * p + grid.phase());
  // 0.6 of a period late: not at once, at the next slot.
  auto next = grid.next(slot, slot + p + p * 3 / 5);
  EXPECT_EQ(next.slot, slot + 2 * p);
  EXPECT_EQ(next.at, slot + 2 * p);
  // A 3.2-period stall: the slot after it.
  next = grid.next(slot, slot + p * 16 / 5);
  EXPECT_EQ(next.slot, slot + 4 * p);
  EXPECT_EQ(next.at, slot + 4 * p);
}

TEST(PollGrid, ThePhaseDependsOnlyOnTheId) {
  EXPECT_EQ(poll_grid("face-1", 20.0).phase(), poll_grid("face-1", 20.0).phase());
  EXPECT_NE(poll_grid("face-1", 20.0).phase(), poll_grid("face-2", 20.0).phase());
}

TEST(PollGrid, TwoHundredStationsSpreadOverThePeriod) {
  // The ids of the load tool: load-0001 ... load-0200. In ten bins of 5 ms each holds 20 if the
  // spread were perfect; no bin may hold twice that, and none may be empty.
  std::array<int, 10> bins{};
  for (int k = 1; k <= 200; ++k) {
    char id[16];
    std::snprintf(id, sizeof id, "load-%04d", k);
    const poll_grid grid(id, 20.0);
    ++bins[static_cast<std::size_t>(grid.phase() / 5ms)];
  }
  EXPECT_LT(*std::max_element(bins.begin(), bins.end()), 40);
  EXPECT_GT(*std::min_element(bins.begin(), bins.end()), 0);
}

}  // namespace
}  // namespace gyrorts::service

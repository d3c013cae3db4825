// replay_memory_test.cpp: what the hub's replay memory costs per remembered fix, measured by a
// counting operator new (its own program: the counter replaces the global one), and its limits.
#include "service/hub/fix_hub.hpp"
#include "service/hub/fix_json.hpp"

#include <gtest/gtest.h>

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {

// Bytes of heap in use through operator new, as the allocator hands them out (malloc_usable_size:
// what the block holds, rounding included; under ASan the size asked for).
std::atomic<long long> live_bytes{0};

void* counted(std::size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  live_bytes.fetch_add(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
  return p;
}

void uncounted(void* p) noexcept {
  if (p == nullptr) return;
  live_bytes.fetch_sub(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
  std::free(p);
}

}  // namespace

void* operator new(std::size_t n) {
  return counted(n);
}
void* operator new[](std::size_t n) {
  return counted(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted(n);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept {
  uncounted(p);
}
void operator delete[](void* p) noexcept {
  uncounted(p);
}
void operator delete(void* p, std::size_t) noexcept {
  uncounted(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  uncounted(p);
}

namespace gyrorts::service {
namespace {

// A fix as the stations publish them: full-precision coordinates of a face, 20 Hz.
fix typical_fix(const std::string& station, std::int64_t seq) {
  fix f;
  f.station = station;
  f.target = "shearer-" + station;
  f.setup_id = 3;
  f.seq = seq;
  f.measured_at = clock::time_point{std::chrono::milliseconds(1797724800000LL + seq * 50)};
  f.received_at = f.measured_at + std::chrono::milliseconds(3);
  const double k = static_cast<double>(seq);
  f.position = {4012345.678912 + 1.1e-4 * k, 501234.567891 + 0.0123 * k, -432.123456 - 1e-5 * k};
  f.geodetic = {36.1302929123 + 1e-9 * k, 120.1234567891 + 1.4e-7 * k, -412.5123 - 1e-5 * k};
  f.covariance = {1.2e-5 + 1e-9 * k, 1e-7, 0, 1e-7, 3.4e-5 + 1e-9 * k, 0, 0, 0, 5.6e-6};
  f.velocity = {0.012 + 1e-6 * k, 0.21, -0.001};
  return f;
}

TEST(replay_memory, at_most_250_bytes_per_remembered_fix) {
  constexpr int stations = 4;
  constexpr std::int64_t per_station = 6000;  // 300 s at 20 Hz: the default span, full
  const long long before = live_bytes.load();
  {
    fix_hub hub;  // the defaults: 300 s per station
    const long long empty = live_bytes.load();
    std::size_t text_bytes = 0;
    for (std::int64_t seq = 1; seq <= per_station; ++seq) {
      for (int s = 0; s < stations; ++s) {
        const auto frame = hub.publish(typical_fix("TS-" + std::to_string(s), seq));
        text_bytes += frame->text.size();
      }
    }
    const long long used = live_bytes.load() - empty;
    const double per_fix = static_cast<double>(used) / (stations * per_station);
    std::printf(
        "replay memory: %lld bytes for %lld fixes: %.1f bytes per fix (the frame's text is "
        "%.0f bytes)\n",
        used, static_cast<long long>(stations * per_station), per_fix,
        static_cast<double>(text_bytes) / (stations * per_station));
    EXPECT_LE(per_fix, 250.0);
    // All of them are still there: replay reaches back to the first.
    const auto all = hub.replay("TS-0", "", 0);
    ASSERT_TRUE(all.has_value());
    EXPECT_EQ(all->size(), static_cast<std::size_t>(per_station));
  }
  EXPECT_EQ(live_bytes.load(), before);  // nothing left behind
}

TEST(replay_memory, the_span_forgets_older_fixes) {
  fix_hub hub(
      {/*ring_capacity=*/0, /*subscriber_queue=*/16, /*ring_span=*/std::chrono::seconds(10)});
  for (std::int64_t seq = 1; seq <= 1000; ++seq) hub.publish(typical_fix("a", seq));  // 50 s
  // Epochs 50 ms apart: the last 10 s are the fixes from seq 800 (its epoch 10 s before seq
  // 1000's).
  EXPECT_FALSE(hub.replay("a", "", 798).has_value());
  const auto r = hub.replay("a", "", 799);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->size(), 201u);
  EXPECT_EQ(r->front()->seq, 800);
  EXPECT_EQ(hub.stats().stations.at(0).fixes, 1000u);
}

TEST(replay_memory, both_limits_apply_the_tighter_wins) {
  fix_hub hub(
      {/*ring_capacity=*/50, /*subscriber_queue=*/16, /*ring_span=*/std::chrono::seconds(10)});
  for (std::int64_t seq = 1; seq <= 1000; ++seq) hub.publish(typical_fix("a", seq));
  EXPECT_FALSE(hub.replay("a", "", 949).has_value());
  EXPECT_EQ(hub.replay("a", "", 950)->size(), 50u);
}

TEST(replay_memory, a_clock_that_steps_back_cannot_grow_it_without_bound) {
  // 2 s of span: at most 100 fixes (50 a second), even when every epoch is the same.
  fix_hub hub(
      {/*ring_capacity=*/0, /*subscriber_queue=*/16, /*ring_span=*/std::chrono::seconds(2)});
  for (std::int64_t seq = 1; seq <= 1000; ++seq) {
    fix f = typical_fix("a", seq);
    f.measured_at = clock::time_point{};
    hub.publish(f);
  }
  EXPECT_FALSE(hub.replay("a", "", 899).has_value());
  EXPECT_EQ(hub.replay("a", "", 900)->size(), 100u);
}

TEST(replay_memory, replayed_frames_are_the_live_text) {
  fix_hub hub;
  std::vector<std::string> live;
  for (std::int64_t seq = 1; seq <= 100; ++seq) {
    fix f = typical_fix("a", seq);
    f.target = seq % 3 == 0 ? "t\"3" : "t1";
    f.quality = static_cast<std::uint32_t>(seq % 16);
    live.push_back(hub.publish(f)->text);
    EXPECT_EQ(live.back(), fix_to_json(f).dump());
  }
  const auto r = hub.replay("a", "", 0);
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->size(), 100u);
  for (std::size_t i = 0; i < r->size(); ++i) {
    EXPECT_EQ((*r)[i]->text, live[i]);
    EXPECT_EQ((*r)[i]->seq, static_cast<std::int64_t>(i + 1));
    EXPECT_EQ((*r)[i]->station, "a");
  }
  const auto only = hub.replay("a", "t\"3", 0);
  ASSERT_TRUE(only.has_value());
  ASSERT_EQ(only->size(), 33u);
  EXPECT_EQ(only->front()->text, live[2]);
  EXPECT_EQ(only->front()->target, "t\"3");
  EXPECT_TRUE(hub.replay("a", "unknown", 0)->empty());
}

}  // namespace
}  // namespace gyrorts::service

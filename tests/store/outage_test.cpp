// outage_test.cpp: PostgreSQL (a private cluster) stopped for 30 s while fixes stream at 20 Hz,
// then started again: every seq is stored exactly once.
#include "service/store/fix_writer.hpp"
#include "tests/store/test_support.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace gyrorts::store_test {
namespace {

using namespace std::chrono_literals;

TEST(Outage, ThirtySecondsWithoutPostgresAt20HzLosesNothing) {
  private_cluster cluster;
  migrate(cluster.url());
  temp_dir journal;
  service::store::writer_options o;
  o.db_url = cluster.url();
  o.journal_dir = journal.path();
  o.srid = 4549;
  o.reconnect_interval = 500ms;
  service::store::fix_writer w(o);

  // A station at 20 Hz on its own thread, for the whole test.
  std::atomic<bool> streaming{true};
  std::atomic<std::int64_t> last_seq{0};
  std::thread station([&] {
    auto next = std::chrono::steady_clock::now();
    for (std::int64_t seq = 1; streaming; ++seq) {
      w.submit(make_fix("st-1", seq));
      last_seq = seq;
      next += 50ms;
      std::this_thread::sleep_until(next);
    }
  });

  std::this_thread::sleep_for(3s);
  const auto before = w.stats();
  EXPECT_TRUE(before.db_up);
  EXPECT_GT(before.rows_committed, 0u);

  cluster.stop();
  const auto stopped_at = std::chrono::steady_clock::now();
  std::uint64_t max_journal = 0;
  bool seen_down = false;
  while (std::chrono::steady_clock::now() - stopped_at < 30s) {
    std::this_thread::sleep_for(500ms);
    const auto s = w.stats();
    seen_down = seen_down || !s.db_up;
    max_journal = std::max(max_journal, s.journal_records);
  }
  const std::int64_t during = last_seq;
  cluster.start();
  std::this_thread::sleep_for(5s);
  streaming = false;
  station.join();
  ASSERT_TRUE(w.wait_idle(60s)) << w.stats().last_error;

  const auto s = w.stats();
  EXPECT_TRUE(seen_down);
  EXPECT_TRUE(s.db_up);
  // 30 s at 20 Hz went to the journal (less the batch that was in flight when the server stopped).
  EXPECT_GT(max_journal, 500u);
  EXPECT_EQ(s.lost, 0u);
  EXPECT_EQ(s.journal_records, 0u);
  const std::int64_t n = last_seq;
  EXPECT_GT(n, during);
  EXPECT_EQ(s.rows_committed + s.rows_replayed, static_cast<std::uint64_t>(n));
  EXPECT_EQ(query_value(cluster.url(),
                        "SELECT count(*) || ' ' || count(DISTINCT seq) || ' ' || min(seq) || ' ' ||"
                        " max(seq) FROM fixes WHERE station = 'st-1'"),
            std::to_string(n) + " " + std::to_string(n) + " 1 " + std::to_string(n));
  w.stop();
}

}  // namespace
}  // namespace gyrorts::store_test

// crash_test.cpp: a writer process killed with SIGKILL mid-stream, then a new writer on the same
// journal: everything that reached the journal (or the database) is stored, exactly once.
#include "service/store/fix_writer.hpp"
#include "tests/store/test_support.hpp"
#include "tests/support/child_process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>

namespace gyrorts::store_test {
namespace {

using namespace std::chrono_literals;

struct crash_outcome {
  std::int64_t last_submitted = 0;
  std::uint64_t last_durable = 0;
};

// Runs store_crash_helper until it reports `durable_target` durable fixes, then SIGKILLs it.
crash_outcome run_and_kill(const std::string& url, const std::string& journal_dir,
                           std::size_t capacity, long period_us, std::uint64_t durable_target) {
  test::child_process helper({.argv = {STORE_CRASH_HELPER, url, journal_dir,
                                       std::to_string(capacity), std::to_string(period_us)}});
  crash_outcome o;
  const auto take = [&o](const std::string& line) {
    std::istringstream ls(line);
    char kind = 0;
    long long value = 0;
    ls >> kind >> value;
    if (kind == 's') o.last_submitted = value;
    if (kind == 'd') o.last_durable = static_cast<std::uint64_t>(value);
  };
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (o.last_durable < durable_target) {
    const auto line = helper.read_line(
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
    if (!line) break;
    take(*line);
  }
  helper.send_signal(SIGKILL);
  // What the child printed before the kill landed still counts: read its stdout to the end.
  while (const auto line = helper.read_line(10s)) take(*line);
  EXPECT_TRUE(helper.wait(10s)) << "the helper outlived SIGKILL by 10 s";
  EXPECT_EQ(helper.terminating_signal(), SIGKILL) << "exit status " << helper.exit_status();
  return o;
}

struct stored {
  std::int64_t count = 0, distinct = 0, min = 0, max = 0;
};

stored recover(const std::string& url, const std::string& journal_dir) {
  service::store::writer_options o;
  o.db_url = url;
  o.journal_dir = journal_dir;
  o.srid = 4549;
  service::store::fix_writer w(o);  // replays what the killed process left
  EXPECT_TRUE(w.wait_idle(60s)) << w.stats().last_error;
  std::istringstream s(query_value(url,
                                   "SELECT count(*) || ' ' || count(DISTINCT seq) || ' ' ||"
                                   " coalesce(min(seq), 0) || ' ' || coalesce(max(seq), 0)"
                                   " FROM fixes WHERE station = 'st-crash'"));
  stored r;
  s >> r.count >> r.distinct >> r.min >> r.max;
  return r;
}

TEST(Crash, KilledWhileTheDatabaseIsDownNothingJournaledIsLost) {
  scratch_db db;
  migrate(db.url());
  temp_dir journal;
  // Port 1 refuses connections: every fix goes through the queue into the journal, in order.
  const auto o = run_and_kill("postgresql://postgres@127.0.0.1:1/none", journal.path().string(),
                              100000, 2000, 400);
  ASSERT_GE(o.last_durable, 400u);
  const stored r = recover(db.url(), journal.path().string());
  EXPECT_EQ(r.count, r.distinct);
  EXPECT_GE(static_cast<std::uint64_t>(r.count), o.last_durable);
  // FIFO queue -> journal: what survived is a prefix 1..n of what was submitted.
  EXPECT_EQ(r.min, 1);
  EXPECT_EQ(r.max, r.count);
  EXPECT_LE(r.max, o.last_submitted + 1);  // the kill may land between a submit and its line
  std::printf("crash (db down): submitted %lld, durable %llu, stored %lld, lost %lld\n",
              static_cast<long long>(o.last_submitted),
              static_cast<unsigned long long>(o.last_durable), static_cast<long long>(r.count),
              static_cast<long long>(o.last_submitted - r.count));
}

TEST(Crash, KilledWhileWritingWithASmallQueueNothingDurableIsLost) {
  scratch_db db;
  migrate(db.url());
  temp_dir journal;
  // A queue of 32 at 5 kHz: batches go to PostgreSQL and the overflow to the journal.
  const auto o = run_and_kill(db.url(), journal.path().string(), 32, 200, 3000);
  ASSERT_GE(o.last_durable, 3000u);
  const stored r = recover(db.url(), journal.path().string());
  EXPECT_EQ(r.count, r.distinct);
  EXPECT_GE(static_cast<std::uint64_t>(r.count), o.last_durable);
  EXPECT_LE(r.max, o.last_submitted + 1);  // the kill may land between a submit and its line
  EXPECT_GE(r.min, 1);
  // The window of loss: at most the queue and the batch in flight (2 x capacity).
  EXPECT_LE(o.last_submitted - r.count, 2 * 32);
  std::printf("crash (db up): submitted %lld, durable %llu, stored %lld, lost %lld\n",
              static_cast<long long>(o.last_submitted),
              static_cast<unsigned long long>(o.last_durable), static_cast<long long>(r.count),
              static_cast<long long>(o.last_submitted - r.count));
}

}  // namespace
}  // namespace gyrorts::store_test

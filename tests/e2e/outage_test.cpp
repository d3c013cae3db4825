// outage_test.cpp: PostgreSQL stopped for 30 s (GYRORTS_FAULT_LONG=1: 120 s) while gyrorts-sim
// streams at 20 Hz through `gyrorts serve`, then started again. The test has a cluster of its own
// ($GYRORTS_PG_SCRIPT start|stop|remove DIR: scripts/pg, or docker/pg-container against
// containers), so the other tests go on beside it.
#include "tests/e2e/e2e_harness.hpp"
#include "tests/e2e/own_cluster.hpp"

#include <cstdio>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

TEST(E2EFaultOutage, PostgresDownThirtySecondsAt20HzEverySeqOnce) {
  const auto outage = seconds(fault_long() ? 120 : 30);
  // LeakSanitizer: exactly the known libpqxx 6.4 leak of a statement whose server died
  // (docs/storage.md, "Known limits"), as the store's tests suppress it; nothing else. Inside the
  // container image no symbolizer runs, so the frame has no function name there: the second line
  // matches the same allocation by its module (a result that libpq allocated and nobody freed).
  scratch_dir files;
  const auto suppressions = files / "lsan.supp";
  std::ofstream(suppressions) << "leak:PQmakeEmptyPGresult\nleak:libpq.so.5\n";
  const auto lsan = env("LSAN_OPTIONS");
  site_options o;
  // The shearer stands still in sight: over the long (120 s) outage a moving one passes behind
  // support-16's leg and the search that follows (DemoScene's subject) would take the stream rate
  // below what this test asserts about the outage.
  o.static_target = true;
  o.serve_env = {
      {"LSAN_OPTIONS", (lsan.empty() ? "" : lsan + ":") + "suppressions=" + suppressions.string()}};
  ASSERT_FALSE(env("GYRORTS_PG_DIR").empty()) << "GYRORTS_PG_DIR must be set (scripts/test)";
  own_cluster cluster("outage");
  o.url = cluster.url;
  single_site site(o);
  const auto port = site.serve->port;
  ASSERT_TRUE(site.flowing(40, seconds(150))) << "never started tracking";
  ASSERT_TRUE(stored_up_to(site.options.url, site.station,
                           site.fixes().back()["seq"].get<std::int64_t>(), seconds(20)));

  pg("stop", cluster.dir);
  const auto down_at = std::chrono::steady_clock::now();
  const auto before = site.fixes().size();
  ASSERT_TRUE(
      eventually([&] { return http_get(port, "/api/v1/health").doc()["database"]["up"] == false; },
                 seconds(15)))
      << "/health never said the database is down";
  std::this_thread::sleep_until(down_at + outage);
  const auto during = site.fixes().size() - before;
  const auto rate = static_cast<double>(during) / std::chrono::duration<double>(outage).count();
  std::printf("outage %lld s: %zu fixes streamed meanwhile (%.1f Hz)\n",
              static_cast<long long>(outage.count()), during, rate);
  // The stream does not wait for the database: 20 Hz go on (tolerating a lost lock or two).
  EXPECT_GT(rate, 15.0);
  const auto journal = metric(port, "gyrorts_db_queue_depth");
  std::printf("queue depth + journal records at the end of the outage: %.0f\n", journal);

  const auto url = pg("start", cluster.dir);
  ASSERT_EQ(url, site.options.url) << "the cluster came back on another URL";
  const auto up_at = std::chrono::steady_clock::now();
  const auto seen = site.fixes().back()["seq"].get<std::int64_t>();
  ASSERT_TRUE(stored_up_to(url, site.station, seen, seconds(90))) << "the journal was not replayed";
  std::printf("everything up to seq %lld stored %.1f s after PostgreSQL came back\n",
              static_cast<long long>(seen),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - up_at).count());
  EXPECT_TRUE(
      eventually([&] { return http_get(port, "/api/v1/health").doc()["database"]["up"] == true; },
                 seconds(15)));
  ASSERT_TRUE(site.flowing(40, seconds(60)));
  EXPECT_EQ(site.serve->stop(), 0);
  expect_stored_as_streamed(url, site.station, site.fixes());
}

}  // namespace
}  // namespace gyrorts::e2e

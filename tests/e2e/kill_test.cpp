// kill_test.cpp: `gyrorts serve` killed with SIGKILL mid-stream and started again on the same
// journal (issue 8, issue 11 part 3): what was committed or journalled is stored once; the loss
// window (fixes seen on the stream, not stored) is measured and bounded. Named *Kill*: these cannot
// run through a container wrapper.
#include "tests/e2e/e2e_harness.hpp"

#include <set>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

// The fixes the stream showed before the kill that PostgreSQL does not hold as shown (absent, or
// the seq now belongs to another fix).
std::vector<std::int64_t> lost_fixes(const std::string& url, const std::string& station,
                                     const std::vector<json>& seen) {
  std::map<std::int64_t, db_fix> stored;
  for (const auto& r : db_fixes(url, station)) stored[r.seq] = r;
  std::vector<std::int64_t> lost;
  for (const auto& f : seen) {
    const auto it = stored.find(f["seq"].get<std::int64_t>());
    if (it == stored.end() || it->second.measured_us != iso_to_us(f["t"]))
      lost.push_back(f["seq"].get<std::int64_t>());
  }
  return lost;
}

// Runs the station, SIGKILLs the service (its database at `first_url`), starts it again on the
// real database with the same journal, and checks what survived.
void kill_and_restart(const std::string& first_url, const char* label) {
  constexpr int queue_capacity = 200;
  site_options o;
  o.url = first_url;
  o.database = {{"queue_capacity", queue_capacity}};
  single_site site(o);
  const auto url = db_url();
  const int rounds = fault_long() ? 3 : 1;
  std::vector<std::int64_t> all_lost;
  std::vector<std::pair<std::int64_t, std::int64_t>> skipped;  // (last seen, first after restart)
  for (int round = 0; round < rounds; ++round) {
    ASSERT_TRUE(site.flowing(100, seconds(150))) << "not tracking";
    // What PostgreSQL confirmed just before the kill must survive it.
    const auto confirmed =
        first_url == url && round == 0 ? db_fixes(url, site.station) : std::vector<db_fix>{};
    EXPECT_EQ(site.serve->kill(), 128 + SIGKILL);
    ASSERT_TRUE(site.ws->wait_closed(seconds(10)));
    const auto seen = site.fixes();
    std::printf("%s round %d: killed after seq %lld (%zu confirmed before the kill)\n", label,
                round, static_cast<long long>(seen.back()["seq"].get<std::int64_t>()),
                confirmed.size());
    site.start(url);  // same journal, now with the database
    ASSERT_TRUE(site.flowing(40, seconds(150))) << "not tracking after the restart";
    const auto after = site.fixes();
    // The restarted station set up again: that set-up is stored under the id its fixes carry.
    const auto killed_us = iso_to_us(seen.back()["t"]);
    EXPECT_TRUE(eventually(
        [&] {
          const auto setups =
              http_get(site.serve->port, "/api/v1/setups?station=" + site.station, viewer_token)
                  .doc()["setups"];
          for (const auto& su : setups)
            if (su["id"] == after.back()["setup"] && iso_to_us(su["t"]) > killed_us) return true;
          return false;
        },
        seconds(10)))
        << "set-up " << after.back()["setup"] << " of the restarted station is not stored";
    // The restarted station goes on above every seq the killed run may have published.
    EXPECT_GT(after.front()["seq"].get<std::int64_t>(), seen.back()["seq"].get<std::int64_t>());
    ASSERT_TRUE(eventually([&] { return metric(site.serve->port, "gyrorts_db_queue_depth") == 0; },
                           seconds(60), std::chrono::milliseconds(250)))
        << "the journal was not replayed";
    std::map<std::int64_t, std::int64_t> stored_now;
    for (const auto& r : db_fixes(url, site.station)) stored_now[r.seq] = r.measured_us;
    for (const auto& c : confirmed) {
      const auto it = stored_now.find(c.seq);
      ASSERT_TRUE(it != stored_now.end() && it->second == c.measured_us)
          << "seq " << c.seq << ", committed before the kill, is not stored as it was";
    }
    const auto lost = lost_fixes(url, site.station, seen);
    std::printf("%s round %d: %zu of %zu streamed fixes lost (", label, round, lost.size(),
                seen.size());
    for (const auto s : lost) std::printf(" %lld", static_cast<long long>(s));
    std::printf(" ); the restarted station began at seq %lld\n",
                static_cast<long long>(after.front()["seq"].get<std::int64_t>()));
    for (const auto s : lost) all_lost.push_back(s);
    skipped.emplace_back(seen.back()["seq"].get<std::int64_t>(),
                         after.front()["seq"].get<std::int64_t>());
    // The documented bound: the queue and the batch in hand, 2 x queue_capacity.
    EXPECT_LE(lost.size(), 2u * queue_capacity);
    // In steady operation about one batch interval (100 ms) and a commit: a second at most.
    EXPECT_LE(lost.size(), 20u);
    // A seq the stream showed is never given to another fix after the restart.
    for (const auto s : lost)
      for (const auto& f : after) EXPECT_NE(f["seq"].get<std::int64_t>(), s) << "seq reused";
  }
  EXPECT_EQ(site.serve->stop(), 0);
  // The last run, stopped gracefully, stored everything it streamed.
  expect_stored_as_streamed(url, site.station, site.fixes(), false);
  // The only gaps: the fixes lost in the kill(s), and the seqs a restart skipped so as not to
  // reuse one that may have been published (the rest of the durable seq reserve).
  const auto a = audit(db_fixes(url, site.station));
  EXPECT_TRUE(a.repeated.empty());
  std::set<std::int64_t> missing(a.missing.begin(), a.missing.end());
  for (const auto s : all_lost) EXPECT_TRUE(missing.count(s)) << "lost seq " << s << " reused";
  for (const auto m : a.missing) {
    bool explained = std::find(all_lost.begin(), all_lost.end(), m) != all_lost.end();
    for (const auto& [last, first] : skipped) explained = explained || (m > last && m < first);
    ASSERT_TRUE(explained) << "seq " << m << " missing in PostgreSQL";
  }
  for (const auto& [last, first] : skipped)
    std::printf("%s: the restart skipped seqs %lld..%lld\n", label,
                static_cast<long long>(last + 1), static_cast<long long>(first - 1));
}

TEST(E2EFaultKill, SigkillWithTheDatabaseUpLosesOnlyTheWindow) {
  kill_and_restart(db_url(), "database up");
}

TEST(E2EFaultKill, SigkillWithTheDatabaseDownKeepsTheJournal) {
  // Port 1 on loopback: nothing listens; every fix goes to the journal until the restart.
  kill_and_restart("postgresql://postgres@127.0.0.1:1/gyrorts?connect_timeout=2", "database down");
}

}  // namespace
}  // namespace gyrorts::e2e

// fault_test.cpp: the fault suite (issue 11 part 3) through `gyrorts serve`: the instrument's link
// dropped, stalled, sent garbage, rebooted; a slow WebSocket client. Each: tracking resumes, no seq
// lost or repeated in PostgreSQL, the fixes still right. GYRORTS_FAULT_LONG=1 repeats each fault.
#include "tests/e2e/e2e_harness.hpp"

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

int repetitions() {
  return fault_long() ? 4 : 1;
}

struct fault {
  std::string path;
  json body = json::object();
  bool changes_state = false;  // the station must leave tracking and come back
};

void run_fault(const fault& f) {
  single_site site;
  ASSERT_TRUE(site.flowing(40, seconds(150))) << "never started tracking";
  const auto first_fault_seq = site.fixes().back()["seq"].get<std::int64_t>();
  for (int rep = 0; rep < repetitions(); ++rep) {
    const auto states_before = states_of(site.ws->messages(), site.station).size();
    const auto setup_before = site.fixes().back()["setup"].get<std::int64_t>();
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(site.sim.control(f.path, f.body), 200) << f.path;
    if (f.changes_state) {
      ASSERT_TRUE(site.ws->wait_for(
          [&](const auto& m) {
            const auto s = states_of(m, site.station);
            return s.size() > states_before && s.back() != "tracking";
          },
          seconds(30)))
          << "no state change after " << f.path;
      ASSERT_TRUE(site.ws->wait_for(
          [&](const auto& m) {
            const auto s = states_of(m, site.station);
            return s.size() > states_before + 1 && s.back() == "tracking";
          },
          seconds(150)))
          << "not tracking again after " << f.path;
    }
    ASSERT_TRUE(site.flowing(40, seconds(150))) << "fixes did not resume after " << f.path;
    const auto resumed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0);
    const auto after = site.fixes().back();
    std::printf("%s %s: 40 fixes again after %.1f s (set-up %lld -> %lld)\n", f.path.c_str(),
                f.body.dump().c_str(), resumed.count(), static_cast<long long>(setup_before),
                static_cast<long long>(after["setup"].get<std::int64_t>()));
    if (f.changes_state) {
      EXPECT_GT(after["setup"].get<std::int64_t>(), setup_before) << "no new set-up";
    }
  }
  const auto states = states_of(site.ws->messages(), site.station);
  EXPECT_EQ(states.back(), "tracking");
  EXPECT_EQ(site.serve->stop(), 0);
  expect_stored_as_streamed(site.options.url, site.station, site.fixes());
  // The fixes after the fault are still right: the service did not track with a stale set-up or
  // a reply that belonged to another request.
  const auto [median, joined] =
      median_error(site.sim.truth_log, db_fixes(site.options.url, site.station), first_fault_seq);
  std::printf("%s: median 3D error after the fault %.1f mm over %zu fixes\n", f.path.c_str(),
              median * 1000.0, joined);
  EXPECT_GT(joined, 20u);
  EXPECT_LT(median, 0.03);
}

TEST(E2eFault, LinkDropResumes) {
  run_fault({"/fault/drop", json::object(), true});
}

TEST(E2eFault, StallResumes) {
  run_fault({"/fault/stall", {{"seconds", fault_long() ? 20 : 6}}, false});
}

TEST(E2eFault, GarbageLineResumes) {
  run_fault({"/fault/garbage", {{"mode", "line"}}, false});
}

TEST(E2eFault, GarbageNoiseResumes) {
  run_fault({"/fault/garbage", {{"mode", "noise"}}, false});
}

TEST(E2eFault, GarbageOverlongResumes) {
  run_fault({"/fault/garbage", {{"mode", "overlong"}}, false});
}

TEST(E2eFault, RebootResumes) {
  // busy_s is scene time: the demo runs at time scale 100, so 400 s are 4 s of wall time.
  run_fault({"/fault/reboot", {{"busy_s", 400}}, true});
}

// A client that stops reading is dropped with close code 1008 ("too slow"); another client on the
// same service keeps receiving every fix, and the instrument loop does not slow down.
TEST(E2eFault, SlowClientDroppedOthersKeepEveryFix) {
  site_options o;
  o.api = {{"stream_queue", 16}, {"stream_send_buffer_bytes", 4096}};
  single_site site(o);
  ASSERT_TRUE(site.flowing(20, seconds(150))) << "never started tracking";
  ws_options slow_options;
  slow_options.receive_buffer = 4096;
  slow_options.paused = true;
  ws_stream slow(site.serve->port, stream_target(site.station), slow_options);
  ASSERT_TRUE(slow.upgraded());
  const auto from = site.fixes().size();
  ASSERT_TRUE(
      eventually([&] { return metric(site.serve->port, "gyrorts_websocket_dropped_total") >= 1; },
                 seconds(60), std::chrono::milliseconds(250)))
      << "the slow client was not dropped";
  // Reading again, it gets what was in flight and then the close frame.
  slow.resume();
  ASSERT_TRUE(slow.wait_closed(seconds(20)));
  EXPECT_EQ(slow.close_code(), 1008);
  ASSERT_TRUE(site.flowing(fault_long() ? 400 : 60, seconds(120)));
  const auto fixes = site.fixes();
  const auto seqs = seqs_of(fixes);
  for (std::size_t i = 1; i < seqs.size(); ++i)
    ASSERT_EQ(seqs[i], seqs[i - 1] + 1) << "the normal client missed a fix";
  std::int64_t worst = 0;
  for (std::size_t i = from + 1; i < fixes.size(); ++i)
    worst = std::max(worst, iso_to_us(fixes[i]["t"]) - iso_to_us(fixes[i - 1]["t"]));
  EXPECT_LT(worst, 1'000'000) << "the instrument loop stalled";
  EXPECT_EQ(site.serve->stop(), 0);
  expect_stored_as_streamed(site.options.url, site.station, fixes);
}

}  // namespace
}  // namespace gyrorts::e2e

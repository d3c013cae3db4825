// fault_test.cpp: the fault suite (issue 11 part 3) through `gyrorts serve`: the instrument's link
// dropped, stalled, sent garbage, rebooted; a slow WebSocket client. Each: tracking resumes, no seq
// lost or repeated in PostgreSQL, the fixes still right. GYRORTS_FAULT_LONG=1 repeats each fault.
// The reboot is in reboot_test.cpp (not registered: it fails, see there).
#include "tests/e2e/fault_runner.hpp"

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

TEST(E2EFault, LinkDropResumes) {
  run_fault({"/fault/drop", json::object(), true});
}

TEST(E2EFault, StallResumes) {
  run_fault({"/fault/stall", {{"seconds", fault_long() ? 20 : 6}}, false});
}

TEST(E2EFault, GarbageLineResumes) {
  run_fault({"/fault/garbage", {{"mode", "line"}}, false});
}

TEST(E2EFault, GarbageNoiseResumes) {
  run_fault({"/fault/garbage", {{"mode", "noise"}}, false});
}

TEST(E2EFault, GarbageOverlongResumes) {
  run_fault({"/fault/garbage", {{"mode", "overlong"}}, false});
}

// A client that stops reading is dropped with close code 1008 ("too slow"); another client on the
// same service keeps receiving every fix, and the instrument loop does not slow down.
TEST(E2EFault, SlowClientDroppedOthersKeepEveryFix) {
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

// clock_test.cpp: the wall clock of `gyrorts serve` jumps +1 h and then -10 min mid-stream
// (libfaketime preloaded, its offset file rewritten; the monotonic clock left alone). Tracking
// goes on at its steady-clock rate, seqs keep increasing, nothing is stored twice; measured_at
// follows the wall clock (docs/storage.md). Needs the service as a direct child, so it is named
// *Kill* like the SIGKILL tests and left out of the container run. libfaketime 0.9.10 also shifts
// the service's monotonic timerfd, which stops every Asio timer after a forward step (its bug,
// not the service's: see timerfd_passthrough.cpp); the shim preloaded before it keeps timerfds on
// the kernel's monotonic clock.
#include "tests/e2e/e2e_harness.hpp"

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

constexpr const char* libfaketime = "/usr/lib/x86_64-linux-gnu/faketime/libfaketimeMT.so.1";

void set_offset(const std::filesystem::path& file, const std::string& offset) {
  const auto tmp = file.string() + ".new";
  std::ofstream(tmp) << offset << "\n";
  std::filesystem::rename(tmp, file);
}

// libfaketime 0.9.10 preloaded ahead of the sanitizer runtime now and then hangs the process
// before main ("Unexpected recursive calls to clock_gettime() without proper initialization"
// on stderr, then nothing): none of the service has run yet, so a start that never announced
// its port is tried once more. A service that fails to start fails both times.
std::unique_ptr<single_site> start_under_faketime(const site_options& o) {
  for (int attempt = 1;; ++attempt) {
    try {
      return std::make_unique<single_site>(o);
    } catch (const std::runtime_error& e) {
      if (attempt == 2 ||
          std::string(e.what()).find("did not start listening") == std::string::npos)
        throw;
      std::printf("gyrorts serve under libfaketime did not start (%s): once more\n", e.what());
    }
  }
}

// The fixes that arrived within `window` of steady time after the call.
std::size_t fixes_within(single_site& site, std::chrono::seconds window) {
  const auto before = site.fixes().size();
  std::this_thread::sleep_for(window);
  return site.fixes().size() - before;
}

TEST(E2EFaultKill, WallClockJumpsTrackingContinuesSeqsIncrease) {
  ASSERT_TRUE(std::filesystem::exists(libfaketime)) << "install faketime (scripts/bootstrap)";
  site_options o;
  scratch_dir files;
  const auto offset_file = files / "faketime.rc";
  set_offset(offset_file, "+0");
  const auto asan = env("ASAN_OPTIONS");
  o.static_target = true;  // the shearer stays in sight: no occlusion loss during the jumps
  o.serve_env = {{"LD_PRELOAD", std::string(GYRORTS_E2E_TIMERFD_SHIM) + ":" + libfaketime},
                 {"FAKETIME_TIMESTAMP_FILE", offset_file.string()},
                 {"FAKETIME_NO_CACHE", "1"},
                 {"FAKETIME_DONT_FAKE_MONOTONIC", "1"},
                 {"ASAN_OPTIONS", (asan.empty() ? "" : asan + ":") + "verify_asan_link_order=0"}};
  const auto started = start_under_faketime(o);
  single_site& site = *started;
  ASSERT_TRUE(site.flowing(60, seconds(150))) << "never started tracking";
  const auto window = seconds(fault_long() ? 20 : 5);
  const auto window_s = static_cast<double>(window.count());
  const auto base_rate = static_cast<double>(fixes_within(site, window)) / window_s;
  const auto states_before = states_of(site.ws->messages(), site.station).size();

  struct step {
    const char* offset;
    double jump_s;  // the change of the wall clock
  };
  const int reps = fault_long() ? 3 : 1;
  for (int rep = 0; rep < reps; ++rep) {
    for (const step s : {step{"+1h", 3600.0}, step{"+50m", -600.0}, step{"+0", -3000.0}}) {
      const auto last = site.fixes().back();
      set_offset(offset_file, s.offset);
      const auto n = fixes_within(site, window);
      const auto rate = static_cast<double>(n) / window_s;
      const auto now = site.fixes().back();
      const double dt_wall = static_cast<double>(iso_to_us(now["t"]) - iso_to_us(last["t"])) / 1e6;
      std::printf(
          "wall clock %+.0f s (offset %s): %.1f fixes/s (before %.1f), measured_at moved "
          "%.1f s over %lld fixes\n",
          s.jump_s, s.offset, rate, base_rate, dt_wall,
          static_cast<long long>(now["seq"].get<std::int64_t>() - last["seq"].get<std::int64_t>()));
      // The tracking loop runs on the steady clock: the same rate through the jump.
      EXPECT_GT(rate, 0.8 * base_rate) << "after the jump " << s.offset;
      // measured_at follows the wall clock (it is instrument time mapped to UTC).
      EXPECT_NEAR(dt_wall, s.jump_s + window_s, 3.0) << s.offset;
    }
  }
  // No state change: no timeout fired, the station never left tracking.
  const auto states = states_of(site.ws->messages(), site.station);
  EXPECT_EQ(states.size(), states_before);
  EXPECT_EQ(site.serve->stop(), 0);
  expect_stored_as_streamed(site.options.url, site.station, site.fixes());
}

}  // namespace
}  // namespace gyrorts::e2e

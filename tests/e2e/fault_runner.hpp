// fault_runner.hpp: one instrument fault through the simulator's control endpoint, repeated
// (GYRORTS_FAULT_LONG=1), and what must hold afterwards: tracking resumed, every seq stored once,
// the fixes after it within 3 cm of the truth.
#pragma once

#include "tests/e2e/e2e_harness.hpp"

namespace gyrorts::e2e {

using std::chrono::seconds;

inline int repetitions() {
  return fault_long() ? 4 : 1;
}

struct fault {
  std::string path;
  json body = json::object();
  bool changes_state = false;  // the station must leave tracking and come back
};

inline void run_fault(const fault& f) {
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

}  // namespace gyrorts::e2e

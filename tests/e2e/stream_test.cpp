// stream_test.cpp: the WebSocket stream of a running `gyrorts serve`: `since` replay from
// PostgreSQL beyond the hub's memory, and two stations at once with one of them faulted.
#include "tests/e2e/e2e_harness.hpp"

#include <algorithm>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

TEST(E2EStream, SinceReplaysFromTheDatabaseWithoutGapOrDuplicate) {
  site_options o;
  o.api = {{"replay_memory", 16}};
  single_site site(o);
  ASSERT_TRUE(site.flowing(200, seconds(150))) << "never tracked 200 fixes";
  const auto live = site.fixes();
  const auto since = live[10]["seq"].get<std::int64_t>();
  // The hub keeps 16; what a client asks for from `since` on is mostly only in PostgreSQL.
  ASSERT_GT(live.back()["seq"].get<std::int64_t>() - since, 100);
  const auto replayed_before = metric(site.serve->port, "gyrorts_websocket_replayed_total");

  ws_stream late(site.serve->port, stream_target(site.station, since));
  ASSERT_TRUE(late.upgraded()) << late.handshake_status();
  ASSERT_TRUE(fixes_flow(late, site.station, 0, live.size() - 11 + 40, seconds(60)));
  const auto got = fixes_of(late.messages(), site.station);
  const auto seqs = seqs_of(got);
  ASSERT_EQ(seqs.front(), since + 1);
  for (std::size_t i = 1; i < seqs.size(); ++i)
    ASSERT_EQ(seqs[i], seqs[i - 1] + 1) << "gap or duplicate at index " << i;
  // Replayed fixes are the live ones, field for field.
  for (std::size_t i = 11; i < live.size(); ++i) EXPECT_EQ(got[i - 11], live[i]) << "index " << i;
  // And the replay came from the database: the hub could not have served it.
  EXPECT_GE(metric(site.serve->port, "gyrorts_websocket_replayed_total") - replayed_before,
            static_cast<double>(live.size() - 11));
  EXPECT_EQ(site.serve->stop(), 0);
}

TEST(E2EStream, TwoStationsOneFaultedTheOtherUnaffected) {
  scratch_dir dir;
  const auto a = unique_id("a"), b = unique_id("b"), target = unique_id("tg");
  sim_process sim_a(dir, "sim-a", demo_scene()), sim_b(dir, "sim-b", demo_scene());
  const auto config =
      demo_config(dir, {{a, sim_a.geocom_port}, {b, sim_b.geocom_port}}, target, 20);
  serve_process serve(dir, config);
  ws_stream ws(serve.port, "/api/v1/stream?access_token=" + std::string(viewer_token));
  ASSERT_TRUE(ws.upgraded());
  ASSERT_TRUE(fixes_flow(ws, a, 0, 40, seconds(150)));
  ASSERT_TRUE(fixes_flow(ws, b, 0, 40, seconds(60)));
  const auto a_before = fixes_of(ws.messages(), a).size();
  const auto b_before = fixes_of(ws.messages(), b).size();
  const auto states_before = states_of(ws.messages(), a).size();
  const auto b_states_before = states_of(ws.messages(), b).size();

  // Station a's link drops: it sets up again; b keeps tracking throughout.
  ASSERT_EQ(sim_a.control("/fault/drop"), 200);
  ASSERT_TRUE(ws.wait_for([&](const auto& m) { return states_of(m, a).size() > states_before; },
                          seconds(30)));
  ASSERT_TRUE(fixes_flow(ws, a, a_before, 20, seconds(150))) << "station a never resumed";
  const auto a_resumed = fixes_of(ws.messages(), a);
  EXPECT_GT(a_resumed.back()["setup"].get<int>(), a_resumed.front()["setup"].get<int>())
      << "station a should set up again after losing its link";
  // b's state never changed (a consistency alert naming b and a, which tracked the same target, is
  // a message in b's unchanged state, not a change of it).
  const auto b_states = states_of(ws.messages(), b);
  EXPECT_TRUE(std::all_of(b_states.begin() + static_cast<std::ptrdiff_t>(b_states_before),
                          b_states.end(), [](const auto& s) { return s == "tracking"; }))
      << "station b changed state";
  const auto b_fixes = fixes_of(ws.messages(), b);
  ASSERT_GT(b_fixes.size(), b_before + 20);
  const auto b_seqs = seqs_of(b_fixes);
  for (std::size_t i = 1; i < b_seqs.size(); ++i) ASSERT_EQ(b_seqs[i], b_seqs[i - 1] + 1);
  // b's epochs kept their rate while a was down (20 Hz: nothing near a second apart).
  std::int64_t worst = 0;
  for (std::size_t i = b_before; i < b_fixes.size(); ++i)
    worst = std::max(worst, iso_to_us(b_fixes[i]["t"]) - iso_to_us(b_fixes[i - 1]["t"]));
  std::printf("station b: %zu fixes while a recovered, largest epoch interval %.0f ms\n",
              b_fixes.size() - b_before, static_cast<double>(worst) / 1000.0);
  EXPECT_LT(worst, 1'000'000);

  // Each station's fixes are its own in /tracks.
  const auto tracks =
      http_get(serve.port, "/api/v1/tracks?target=" + target + "&station=" + b + "&limit=100000",
               viewer_token);
  ASSERT_EQ(tracks.status, 200);
  const auto b_track = tracks.doc()["fixes"];
  for (const auto& f : b_track) ASSERT_EQ(f["station"], b);
  EXPECT_EQ(serve.stop(), 0);
  for (const auto& s : {a, b}) {
    const auto au = audit(db_fixes(db_url(), s));
    EXPECT_TRUE(au.missing.empty() && au.repeated.empty())
        << s << ": " << au.missing.size() << " missing, " << au.repeated.size() << " repeated";
    EXPECT_GE(au.max, seqs_of(fixes_of(ws.messages(), s)).back());
  }
  dump_states(ws);
  if (::testing::Test::HasFailure()) dir.keep();
}

}  // namespace
}  // namespace gyrorts::e2e

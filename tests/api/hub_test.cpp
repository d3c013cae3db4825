// hub_test.cpp: the fix hub (one serialisation, ring, replay coverage, filters, drops) and fix
// JSON.
#include "service/hub/fix_hub.hpp"
#include "service/hub/fix_json.hpp"
#include "tests/api/memory_backend.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/use_future.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

namespace gyrorts::service {
namespace {

using api::testing::memory_backend;

std::vector<shared_frame> drain(boost::asio::io_context& io,
                                const std::shared_ptr<subscription>& sub, std::size_t n) {
  auto fut = boost::asio::co_spawn(
      io,
      [sub, n]() -> boost::asio::awaitable<std::vector<shared_frame>> {
        std::vector<shared_frame> out;
        while (out.size() < n) {
          auto f = co_await sub->next();
          if (!f) break;
          out.push_back(std::move(f));
        }
        co_return out;
      },
      boost::asio::use_future);
  io.restart();
  io.run();
  return fut.get();
}

TEST(fix_json, utc_format_has_microseconds_and_round_trips) {
  // 2024-05-01T08:30:00.123456Z built from the civil date, independently of format_utc.
  const auto day = std::chrono::sys_days{std::chrono::year{2024} / 5 / 1};
  const auto t = clock::time_point{std::chrono::duration_cast<clock::duration>(
      (day + std::chrono::hours(8) + std::chrono::minutes(30) + std::chrono::microseconds(123456))
          .time_since_epoch())};
  EXPECT_EQ(format_utc(t), "2024-05-01T08:30:00.123456Z");
  EXPECT_EQ(parse_utc("2024-05-01T08:30:00.123456Z"), t);
  EXPECT_EQ(parse_utc("2024-05-01T10:30:00.123456+02:00"), t);
  EXPECT_EQ(parse_utc("2024-05-01T08:30:00Z"), t - std::chrono::microseconds(123456));
  for (const char* bad : {"", "2024-05-01", "2024-13-01T00:00:00Z", "2024-02-30T00:00:00Z",
                          "2024-05-01T24:00:00Z", "2024-05-01T08:30:00", "2024-05-01T08:30:00.Z",
                          "2024-05-01T08:30:00Zjunk", "x024-05-01T08:30:00Z"}) {
    EXPECT_FALSE(parse_utc(bad).has_value()) << bad;
  }
}

TEST(fix_json, fix_message_has_the_stream_format) {
  const fix f = memory_backend::make_fix("s1", "t1", 10);
  const auto j = fix_to_json(f);
  EXPECT_EQ(j["type"], "fix");
  EXPECT_EQ(j["station"], "s1");
  EXPECT_EQ(j["target"], "t1");
  EXPECT_EQ(j["setup"], f.setup_id);
  EXPECT_EQ(j["seq"], 10);
  EXPECT_EQ(parse_utc(j["t"].get<std::string>()), f.measured_at);
  EXPECT_DOUBLE_EQ(j["northing"].get<double>(), f.position.northing);
  EXPECT_DOUBLE_EQ(j["easting"].get<double>(), f.position.easting);
  EXPECT_DOUBLE_EQ(j["height"].get<double>(), f.position.height);
  EXPECT_DOUBLE_EQ(j["sigma"]["northing"].get<double>(), std::sqrt(f.covariance[0]));
  EXPECT_DOUBLE_EQ(j["sigma"]["easting"].get<double>(), std::sqrt(f.covariance[4]));
  EXPECT_DOUBLE_EQ(j["sigma"]["height"].get<double>(), std::sqrt(f.covariance[8]));
  EXPECT_DOUBLE_EQ(j["velocity"]["easting"].get<double>(), f.velocity[1]);
  EXPECT_EQ(j["quality"], nlohmann::json::array({"predicted"}));  // seq 10: every fifth
  EXPECT_EQ(fix_to_json(memory_backend::make_fix("s1", "t1", 11))["quality"],
            nlohmann::json::array());
}

TEST(fix_json, state_message_has_the_stream_format) {
  station_event e;
  e.station = "s2";
  e.state = "tracking";
  e.from_state = "target_found";
  e.reason = "accept";
  e.t = clock::time_point{} + std::chrono::seconds(1714552200);
  const auto j = event_to_json(e);
  EXPECT_EQ(j, (nlohmann::json{{"type", "state"},
                               {"station", "s2"},
                               {"state", "tracking"},
                               {"reason", "accept"},
                               {"t", format_utc(e.t)}}));
  EXPECT_EQ(event_record_to_json(e)["from"], "target_found");
}

TEST(fix_hub, serialises_once_and_every_subscriber_shares_the_frame) {
  boost::asio::io_context io;
  fix_hub hub;
  auto a = hub.subscribe(io.get_executor(), {});
  auto b = hub.subscribe(io.get_executor(), {});
  hub.publish(memory_backend::make_fix("s1", "t1", 1));
  const auto fa = drain(io, a, 1);
  const auto fb = drain(io, b, 1);
  ASSERT_EQ(fa.size(), 1u);
  ASSERT_EQ(fb.size(), 1u);
  EXPECT_EQ(fa[0].get(), fb[0].get());  // the same object, serialised once
  EXPECT_EQ(nlohmann::json::parse(fa[0]->text),
            fix_to_json(memory_backend::make_fix("s1", "t1", 1)));
}

TEST(fix_hub, filters_by_station_and_target_but_passes_state_of_the_station) {
  boost::asio::io_context io;
  fix_hub hub;
  auto sub = hub.subscribe(io.get_executor(), {"s1", "t2"});
  hub.publish(memory_backend::make_fix("s1", "t1", 1));
  hub.publish(memory_backend::make_fix("s2", "t2", 1));
  hub.publish(memory_backend::make_fix("s1", "t2", 2));
  station_event e;
  e.station = "s2";
  hub.publish(e);
  e.station = "s1";
  hub.publish(e);
  const auto got = drain(io, sub, 2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0]->seq, 2);
  EXPECT_EQ(got[0]->target, "t2");
  EXPECT_EQ(got[1]->type, stream_frame::kind::state);
  EXPECT_EQ(got[1]->station, "s1");
}

TEST(fix_hub, target_frames_are_matched_on_the_target_only_and_not_kept_for_replay) {
  boost::asio::io_context io;
  fix_hub hub;
  auto by_station = hub.subscribe(io.get_executor(), {"s1", ""});
  auto by_target = hub.subscribe(io.get_executor(), {"", "t2"});
  hub.publish_target("t1", clock::now(), R"({"type":"target","target":"t1"})");
  hub.publish_target("t2", clock::now(), R"({"type":"target","target":"t2"})");
  const auto a = drain(io, by_station, 2);
  ASSERT_EQ(a.size(), 2u);  // a fused track belongs to no one station
  EXPECT_EQ(a[0]->type, stream_frame::kind::target);
  const auto b = drain(io, by_target, 1);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0]->target, "t2");
  EXPECT_EQ(b[0]->text, R"({"type":"target","target":"t2"})");
  EXPECT_FALSE(hub.replay("", "t2", 0).has_value());
}

TEST(fix_hub, replay_from_memory_and_coverage) {
  fix_hub hub({/*ring_capacity=*/5, /*subscriber_queue=*/8});
  EXPECT_FALSE(hub.replay("s1", "", 0).has_value());  // nothing known: ask the store
  for (int seq = 1; seq <= 8; ++seq) hub.publish(memory_backend::make_fix("s1", "t1", seq));
  // The ring keeps seq 4..8.
  auto r = hub.replay("s1", "", 5);
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ(r->front()->seq, 6);
  EXPECT_EQ(r->back()->seq, 8);
  EXPECT_EQ(hub.replay("s1", "", 3)->size(), 5u);     // seq 4 is the oldest kept: still covered
  EXPECT_FALSE(hub.replay("s1", "", 2).has_value());  // seq 3 is gone
  EXPECT_TRUE(hub.replay("s1", "", 8)->empty());      // up to date
  EXPECT_TRUE(hub.replay("s1", "t2", 3)->empty());    // no fix of t2
  EXPECT_FALSE(hub.replay("s2", "", 0).has_value());
}

TEST(fix_hub, a_full_subscriber_is_dropped_and_counted_others_keep_receiving) {
  boost::asio::io_context io;
  fix_hub hub({64, 4});
  auto slow = hub.subscribe(io.get_executor(), {});
  auto fast = hub.subscribe(io.get_executor(), {});
  std::size_t fast_got = 0;
  for (int seq = 1; seq <= 20; ++seq) {
    hub.publish(memory_backend::make_fix("s1", "t1", seq));
    fast_got += drain(io, fast, 1).size();  // the fast one keeps up; the slow one never reads
  }
  EXPECT_EQ(fast_got, 20u);
  EXPECT_TRUE(slow->dropped());
  EXPECT_FALSE(fast->dropped());
  EXPECT_EQ(hub.stats().dropped, 1u);
  EXPECT_EQ(hub.stats().subscribers, 1u);
  EXPECT_TRUE(drain(io, slow, 1).empty());  // next() ends at once
}

TEST(fix_hub, drain_takes_the_queued_backlog_in_order_without_waiting) {
  boost::asio::io_context io;
  fix_hub hub({64, 16});
  auto sub = hub.subscribe(io.get_executor(), {});
  std::vector<shared_frame> out;
  EXPECT_EQ(sub->drain(out, 10), 0u);  // nothing queued: returns at once
  for (int seq = 1; seq <= 6; ++seq) hub.publish(memory_backend::make_fix("s1", "t1", seq));
  EXPECT_EQ(sub->drain(out, 4), 4u);  // at most `max`
  EXPECT_EQ(sub->drain(out, 10), 2u);
  EXPECT_EQ(sub->drain(out, 10), 0u);
  ASSERT_EQ(out.size(), 6u);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i]->seq, static_cast<int>(i) + 1);
  hub.publish(memory_backend::make_fix("s1", "t1", 7));
  sub->cancel();
  EXPECT_EQ(sub->drain(out, 10), 0u);  // an ended subscription hands out nothing more
  EXPECT_TRUE(drain(io, sub, 1).empty());
}

TEST(fix_hub, close_ends_every_subscription_and_later_ones) {
  boost::asio::io_context io;
  fix_hub hub;
  auto sub = hub.subscribe(io.get_executor(), {});
  hub.close();
  EXPECT_TRUE(drain(io, sub, 1).empty());
  EXPECT_FALSE(sub->dropped());
  auto late = hub.subscribe(io.get_executor(), {});
  EXPECT_TRUE(drain(io, late, 1).empty());
}

TEST(fix_hub, stats_count_fixes_latency_and_rate) {
  fix_hub hub;
  fix f = memory_backend::make_fix("s1", "t1", 1);
  f.measured_at = clock::now() - std::chrono::seconds(20);  // outside the 10 s rate window
  hub.publish(f);
  f.seq = 2;
  f.measured_at = clock::now() - std::chrono::milliseconds(30);  // 30 ms old: bucket (25, 50] ms
  hub.publish(f);
  const auto s = hub.stats();
  EXPECT_EQ(s.fixes, 2u);
  ASSERT_EQ(s.stations.size(), 1u);
  EXPECT_EQ(s.stations[0].last_seq, 2);
  EXPECT_DOUBLE_EQ(s.stations[0].fix_rate_hz, 0.1);
  // Bucket 3 is (0.025, 0.05]; the 20 s one is above the last bound.
  EXPECT_EQ(s.latency_counts[3], 1u);
  EXPECT_EQ(s.latency_counts.back(), 1u);
}

TEST(fix_hub, concurrent_publishers_and_subscribers_are_safe) {
  boost::asio::io_context io;
  fix_hub hub({1024, 100000});
  auto sub = hub.subscribe(io.get_executor(), {});
  std::vector<std::thread> threads;
  for (const char* station : {"s1", "s2", "s3"}) {
    threads.emplace_back([&hub, station] {
      for (int seq = 1; seq <= 2000; ++seq)
        hub.publish(memory_backend::make_fix(station, "t1", seq));
    });
  }
  for (auto& t : threads) t.join();
  const auto got = drain(io, sub, 6000);
  EXPECT_EQ(got.size(), 6000u);
  std::map<std::string, std::int64_t> last;
  for (const auto& f : got) {
    EXPECT_GT(f->seq, last[f->station]);  // per-station order is kept
    last[f->station] = f->seq;
  }
}

}  // namespace
}  // namespace gyrorts::service

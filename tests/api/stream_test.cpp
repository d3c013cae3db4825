// stream_test.cpp: the WebSocket stream: auth, filters, since replay, two stations, slow clients.
#include "service/hub/fix_json.hpp"
#include "tests/api/test_harness.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <limits>
#include <thread>

namespace gyrorts::api::testing {
namespace {

std::vector<std::int64_t> read_seqs(ws_client& ws, std::size_t n) {
  std::vector<std::int64_t> out;
  while (out.size() < n) {
    auto m = ws.read();
    if (!m) break;
    if ((*m)["type"] == "fix") out.push_back((*m)["seq"].get<std::int64_t>());
  }
  return out;
}

std::vector<std::int64_t> range(std::int64_t from, std::int64_t to) {
  std::vector<std::int64_t> out;
  for (auto i = from; i <= to; ++i) out.push_back(i);
  return out;
}

// Publishes only after the client is subscribed (its client count is visible in the counters).
void wait_for_clients(running_server& server, std::uint64_t n) {
  for (int i = 0; i < 500 && server.backend().hub().stats().subscribers < n; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GE(server.backend().hub().stats().subscribers, n);
}

TEST(stream, live_fixes_and_state_messages_in_the_stream_format) {
  running_server server;
  ws_client ws(server.port(), "/api/v1/stream", viewer_token);
  ASSERT_EQ(ws.handshake_status(), 101u);
  wait_for_clients(server, 1);
  const auto f = memory_backend::make_fix("s1", "t1", 1);
  server.backend().record(f);
  auto m = ws.read();
  ASSERT_TRUE(m);
  EXPECT_EQ(*m, service::fix_to_json(f));
  http_call(server.port(), boost::beast::http::verb::post, "/api/v1/stations/s2/commands",
            operator_token, R"({"command":"level"})");
  m = ws.read();
  ASSERT_TRUE(m);
  EXPECT_EQ((*m)["type"], "state");
  EXPECT_EQ((*m)["station"], "s2");
  EXPECT_EQ((*m)["state"], "levelling");
  EXPECT_EQ((*m)["reason"], "level");
  EXPECT_TRUE(service::parse_utc((*m)["t"].get<std::string>()).has_value());
}

TEST(stream, auth_by_header_or_access_token_and_refusals) {
  running_server server;
  EXPECT_EQ(ws_client(server.port(), "/api/v1/stream").handshake_status(), 401u);
  EXPECT_EQ(ws_client(server.port(), "/api/v1/stream", "nope").handshake_status(), 401u);
  EXPECT_EQ(ws_client(server.port(), "/api/v1/stream?access_token=nope").handshake_status(), 401u);
  EXPECT_EQ(ws_client(server.port(), std::string("/api/v1/stream?access_token=") + viewer_token)
                .handshake_status(),
            101u);
  EXPECT_EQ(ws_client(server.port(), std::string("/api/v1/stream?access_token=") + operator_token)
                .handshake_status(),
            101u);
  EXPECT_EQ(ws_client(server.port(), "/api/v1/stream?station=s9", viewer_token).handshake_status(),
            404u);
  EXPECT_EQ(ws_client(server.port(), "/api/v1/stream?target=t9", viewer_token).handshake_status(),
            404u);
  EXPECT_EQ(ws_client(server.port(), "/api/v1/stream?since=abc", viewer_token).handshake_status(),
            400u);
  EXPECT_EQ(ws_client(server.port(), "/api/v1/stream?since=-1", viewer_token).handshake_status(),
            422u);
  // The token never reaches the log, whichever way it came.
  for (const auto& line : server.log_lines()) {
    EXPECT_EQ(line.find(viewer_token), std::string::npos) << line;
    EXPECT_EQ(line.find(operator_token), std::string::npos) << line;
  }
  server_config open = test_config();
  open.allow_anonymous_reads = true;
  running_server anonymous(open);
  EXPECT_EQ(ws_client(anonymous.port(), "/api/v1/stream").handshake_status(), 101u);
  EXPECT_EQ(ws_client(anonymous.port(), "/api/v1/stream", "nope").handshake_status(), 401u);
}

// A burst: the frames that queue up while one batch is written go out together in one write; each
// is still its own message, in order, with the hub's text, and the stream closes cleanly after.
TEST(stream, a_burst_arrives_whole_and_in_order_message_by_message) {
  running_server server(test_config(), {/*ring_capacity=*/0, /*subscriber_queue=*/8192,
                                        /*ring_span=*/std::chrono::seconds(300)});
  ws_client ws(server.port(), "/api/v1/stream", viewer_token);
  ASSERT_EQ(ws.handshake_status(), 101u);
  wait_for_clients(server, 1);
  constexpr int n = 3000;
  std::thread publisher([&] {
    for (int seq = 1; seq <= n; ++seq)
      server.backend().record(memory_backend::make_fix("s1", "t1", seq));
  });
  int got = 0;
  for (int seq = 1; seq <= n; ++seq) {
    const auto m = ws.read();
    if (!m) break;
    ASSERT_EQ(*m, service::fix_to_json(memory_backend::make_fix("s1", "t1", seq)));
    ++got;
  }
  publisher.join();
  EXPECT_EQ(got, n);
  EXPECT_EQ(server.backend().hub().stats().dropped, 0u);
  ws.close();  // the close handshake, after the held writes
  for (int i = 0; i < 400 && server.backend().hub().stats().subscribers > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(server.backend().hub().stats().subscribers, 0u);
}

TEST(stream, since_replays_from_memory_then_goes_live_without_duplicates) {
  running_server server;
  for (int seq = 1; seq <= 10; ++seq)
    server.backend().record(memory_backend::make_fix("s1", "t1", seq));
  ws_client ws(server.port(), "/api/v1/stream?station=s1&since=4", viewer_token);
  ASSERT_EQ(ws.handshake_status(), 101u);
  EXPECT_EQ(read_seqs(ws, 6), range(5, 10));
  server.backend().record(memory_backend::make_fix("s1", "t1", 11));
  server.backend().record(memory_backend::make_fix("s2", "t1", 12));  // another station: filtered
  server.backend().record(memory_backend::make_fix("s1", "t1", 13));
  EXPECT_EQ(read_seqs(ws, 2), (std::vector<std::int64_t>{11, 13}));
  EXPECT_EQ(server.backend().fixes_since_calls(), 0u);  // memory sufficed
}

TEST(stream, since_older_than_memory_replays_from_the_database) {
  running_server server(test_config(), {/*ring_capacity=*/3, /*subscriber_queue=*/1024});
  for (int seq = 1; seq <= 20; ++seq)
    server.backend().store_only(memory_backend::make_fix("s1", "t1", seq));
  for (int seq = 21; seq <= 25; ++seq)
    server.backend().record(memory_backend::make_fix("s1", "t2", seq));
  ws_client ws(server.port(), "/api/v1/stream?since=5", viewer_token);
  ASSERT_EQ(ws.handshake_status(), 101u);
  EXPECT_EQ(read_seqs(ws, 20), range(6, 25));
  EXPECT_GE(server.backend().fixes_since_calls(), 1u);
  // With a target filter only that target's fixes come back.
  ws_client t2(server.port(), "/api/v1/stream?station=s1&target=t2&since=0", viewer_token);
  EXPECT_EQ(read_seqs(t2, 5), range(21, 25));
}

TEST(stream, two_stations_streaming_at_once) {
  running_server server;
  ws_client all(server.port(), "/api/v1/stream", viewer_token);
  ws_client only_s2(server.port(), "/api/v1/stream?station=s2", viewer_token);
  wait_for_clients(server, 2);
  constexpr int n = 300;
  std::vector<std::thread> stations;
  for (const char* id : {"s1", "s2"}) {
    stations.emplace_back([&server, id] {
      for (int seq = 1; seq <= n; ++seq)
        server.backend().record(memory_backend::make_fix(id, "t1", seq));
    });
  }
  std::map<std::string, std::vector<std::int64_t>> got;
  for (int i = 0; i < 2 * n; ++i) {
    auto m = all.read();
    ASSERT_TRUE(m) << "after " << i;
    got[(*m)["station"].get<std::string>()].push_back((*m)["seq"].get<std::int64_t>());
  }
  for (auto& t : stations) t.join();
  EXPECT_EQ(got["s1"], range(1, n));
  EXPECT_EQ(got["s2"], range(1, n));
  EXPECT_EQ(read_seqs(only_s2, n), range(1, n));
}

TEST(stream, a_slow_client_is_dropped_with_1008_while_others_keep_receiving) {
  server_config config = test_config();
  config.stream_send_buffer = 16 * 1024;
  running_server server(config, {/*ring_capacity=*/64, /*subscriber_queue=*/16});
  ws_client slow(server.port(), "/api/v1/stream", viewer_token, /*receive_buffer=*/4096);
  ws_client fast(server.port(), "/api/v1/stream", viewer_token);
  wait_for_clients(server, 2);
  std::atomic<std::int64_t> fast_seen{0};
  std::atomic<bool> fast_failed{false};
  // The last seq the fast client must see; set before that fix is published.
  std::atomic<std::int64_t> last{std::numeric_limits<std::int64_t>::max()};
  std::thread reader([&] {
    while (fast_seen.load() < last.load()) {
      auto m = fast.read(std::chrono::seconds(10));
      if (!m) {
        fast_failed = true;
        return;
      }
      if ((*m)["seq"].get<std::int64_t>() != fast_seen.load() + 1) fast_failed = true;
      fast_seen = (*m)["seq"].get<std::int64_t>();
    }
  });
  // Publish (never faster than the fast client reads) until the hub drops the slow one.
  std::int64_t seq = 0;
  while (server.backend().hub().stats().dropped == 0 && seq < 200000 && !fast_failed.load()) {
    server.backend().record(memory_backend::make_fix("s1", "t1", ++seq));
    while (fast_seen.load() < seq - 8 && !fast_failed.load()) std::this_thread::yield();
  }
  for (int extra = 0; extra < 50; ++extra) {
    if (extra == 49) last = seq + 1;
    server.backend().record(memory_backend::make_fix("s1", "t1", ++seq));
    while (fast_seen.load() < seq - 8 && !fast_failed.load()) std::this_thread::yield();
  }
  reader.join();
  EXPECT_FALSE(fast_failed.load());
  EXPECT_EQ(fast_seen.load(), seq);
  EXPECT_EQ(server.backend().hub().stats().dropped, 1u);
  // The slow client reads what reached it, then the close frame.
  std::size_t slow_got = 0;
  while (slow.read(std::chrono::seconds(10))) ++slow_got;
  EXPECT_EQ(slow.close_code(), 1008);
  EXPECT_LT(slow_got, static_cast<std::size_t>(seq));
  const auto metrics =
      http_call(server.port(), boost::beast::http::verb::get, "/api/v1/metrics", viewer_token).body;
  EXPECT_NE(metrics.find("gyrorts_websocket_dropped_total 1\n"), std::string::npos);
}

TEST(stream, a_client_that_never_reads_is_cut_off_after_the_write_timeout) {
  server_config config = test_config();
  config.stream_send_buffer = 16 * 1024;
  config.stream_write_timeout = std::chrono::milliseconds(300);
  running_server server(config, {/*ring_capacity=*/64, /*subscriber_queue=*/16});
  ws_client stalled(server.port(), "/api/v1/stream", viewer_token, /*receive_buffer=*/4096);
  wait_for_clients(server, 1);
  for (std::int64_t seq = 1; seq <= 5000 && server.backend().hub().stats().dropped == 0; ++seq)
    server.backend().record(memory_backend::make_fix("s1", "t1", seq));
  EXPECT_EQ(server.backend().hub().stats().dropped, 1u);
  // Its last write or the close handshake never completes: after the write timeout the watchdog
  // closes the connection and the server forgets it.
  const auto& clients = server.api().counters().websocket_clients;
  for (int i = 0; i < 500 && clients.load() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(clients.load(), 0u);
}

TEST(stream, shutdown_closes_streams_with_going_away) {
  auto server = std::make_unique<running_server>();
  ws_client ws(server->port(), "/api/v1/stream", viewer_token);
  wait_for_clients(*server, 1);
  std::thread stopper([&] { server->shutdown(); });
  EXPECT_FALSE(ws.read(std::chrono::seconds(10)).has_value());
  EXPECT_EQ(ws.close_code(), 1001);
  stopper.join();
}

}  // namespace
}  // namespace gyrorts::api::testing

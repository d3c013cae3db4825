// client_test.cpp: the GeoCOM client against a scripted peer over loopback (and a pty for serial).
#include "drivers/geocom/client.hpp"
#include "drivers/geocom/rpc_aut.hpp"
#include "drivers/geocom/rpc_com.hpp"
#include "drivers/geocom/rpc_tmc.hpp"
#include "tests/drivers/scripted_peer.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/detached.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <stdlib.h>

namespace gyrorts::geocom {
namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;
using testing::answer;
using testing::scripted_peer;
using testing::seen_request;
using testing::step;

config loopback(std::uint16_t port) {
  config c;
  c.host = "127.0.0.1";
  c.port = port;
  c.connect_timeout = 1000ms;
  c.reconnect_initial = 20ms;
  c.reconnect_max = 40ms;
  c.reconnect_attempts = 3;
  return c;
}

// Runs `body` on the client's strand until it finishes (or 20 s pass).
template <class Body>
void run(asio::io_context& io, geocom_client& client, Body body) {
  bool done = false;
  asio::co_spawn(
      client.get_executor(),
      [&]() -> asio::awaitable<void> {
        co_await body();
        done = true;
        io.stop();
      },
      [](std::exception_ptr e) {
        if (e) std::rethrow_exception(e);
      });
  io.run_for(20s);
  ASSERT_TRUE(done) << "the test coroutine did not finish";
}

TEST(GeocomClient, CallSendsTridAndMatchesReply) {
  asio::io_context io;
  scripted_peer peer(io, [](const seen_request& r) {
    return std::vector<step>{answer(r.parsed, 0, {"\"TS60\""})};
  });
  geocom_client client(io.get_executor(), loopback(peer.port()));
  run(io, client, [&]() -> asio::awaitable<void> {
    EXPECT_TRUE(co_await client.connect());
    const auto before = drivers::clock::now();
    auto first = co_await client.call(csv_get_instrument_name_request(), 1s);
    EXPECT_TRUE(first);
    if (!first) co_return;
    EXPECT_EQ(first->message.trid, 0);
    EXPECT_GE(first->received_at, before);
    auto name = parse_csv_get_instrument_name(first->message);
    EXPECT_TRUE(name);
    if (name) {
      EXPECT_EQ(name->name, "TS60");
    }
    auto second = co_await client.call(com_null_proc_request(), 1s);
    EXPECT_TRUE(second);
    if (second) {
      EXPECT_EQ(second->message.trid, 1);
    }
  });
  ASSERT_EQ(peer.requests().size(), 2u);
  EXPECT_EQ(peer.requests()[0].wire, "%R1Q,5004,0:");
  EXPECT_EQ(peer.requests()[1].wire, "%R1Q,0,1:");
}

TEST(GeocomClient, TimeoutWhenNoReply) {
  asio::io_context io;
  scripted_peer peer(io, [](const seen_request&) { return std::vector<step>{}; });
  geocom_client client(io.get_executor(), loopback(peer.port()));
  run(io, client, [&]() -> asio::awaitable<void> {
    const auto start = std::chrono::steady_clock::now();
    auto r = co_await client.call(com_null_proc_request(), 150ms);
    const auto elapsed = std::chrono::steady_clock::now() - start;
    EXPECT_FALSE(r);
    if (!r) {
      EXPECT_EQ(r.error(), client_errc::timeout);
    }
    EXPECT_GE(elapsed, 150ms);
    EXPECT_TRUE(client.is_open());  // a timeout does not close the link
  });
}

TEST(GeocomClient, StaleReplyAfterTimeoutIsDiscarded) {
  asio::io_context io;
  scripted_peer peer(io, [](const seen_request& r) {
    if (r.parsed.rpc == rpc::tmc_get_angle5) {  // late: after the client gave up
      step late = answer(r.parsed, 0, {"1.25", "1.5"});
      late.delay = 300ms;
      return std::vector<step>{late};
    }
    return std::vector<step>{answer(r.parsed, 0, {"87", "0", "0"})};
  });
  geocom_client client(io.get_executor(), loopback(peer.port()));
  run(io, client, [&]() -> asio::awaitable<void> {
    auto late = co_await client.call(tmc_get_angle5_request(incline_prg::automatic), 100ms);
    EXPECT_FALSE(late);
    if (!late) {
      EXPECT_EQ(late.error(), client_errc::timeout);
    }
    auto next = co_await client.call(csv_check_power_request(), 2s);
    EXPECT_TRUE(next);
    if (!next) co_return;
    EXPECT_EQ(next->message.trid, 1);
    auto power = parse_csv_check_power(next->message);
    EXPECT_TRUE(power);
    if (power) {
      EXPECT_EQ(power->capacity_percent, 87);
    }
    EXPECT_EQ(client.stale_discarded(), 1u);
  });
}

TEST(GeocomClient, DropMidReplyIsLinkDown) {
  asio::io_context io;
  scripted_peer peer(io, [](const seen_request&) {
    return std::vector<step>{step{"%R1P,0,0:0,1.2", 0ms, true}};
  });
  geocom_client client(io.get_executor(), loopback(peer.port()));
  run(io, client, [&]() -> asio::awaitable<void> {
    auto r = co_await client.call(tmc_get_angle5_request(incline_prg::automatic), 2s);
    EXPECT_FALSE(r);
    if (!r) {
      EXPECT_EQ(r.error(), client_errc::link_down);
    }
    EXPECT_FALSE(client.is_open());
  });
}

TEST(GeocomClient, ReconnectsOnTheNextCall) {
  asio::io_context io;
  scripted_peer peer(io, [](const seen_request& r) {
    step s = answer(r.parsed, 0);
    s.hang_up = r.connection == 0;  // the first connection drops after its reply
    return std::vector<step>{s};
  });
  geocom_client client(io.get_executor(), loopback(peer.port()));
  run(io, client, [&]() -> asio::awaitable<void> {
    EXPECT_TRUE(co_await client.call(com_null_proc_request(), 1s));
    // The peer hung up; the next call notices (link down) ...
    auto dropped = co_await client.call(com_null_proc_request(), 1s);
    EXPECT_FALSE(dropped);
    // ... and the one after reconnects.
    auto again = co_await client.call(com_null_proc_request(), 1s);
    EXPECT_TRUE(again);
  });
  EXPECT_EQ(peer.connections(), 2);
  ASSERT_FALSE(peer.requests().empty());
  EXPECT_EQ(peer.requests().back().connection, 1);
}

TEST(GeocomClient, ReconnectGivesUpWithBackoff) {
  asio::io_context io;
  scripted_peer peer(io, [](const seen_request&) { return std::vector<step>{}; });
  const std::uint16_t port = peer.port();
  peer.stop_listening();
  config c = loopback(port);  // 3 attempts: waits of 20 ms and then 40 ms between them
  geocom_client client(io.get_executor(), c);
  run(io, client, [&]() -> asio::awaitable<void> {
    const auto start = std::chrono::steady_clock::now();
    auto r = co_await client.call(com_null_proc_request(), 1s);
    const auto elapsed = std::chrono::steady_clock::now() - start;
    EXPECT_FALSE(r);
    if (!r) {
      EXPECT_EQ(r.error(), client_errc::connect_failed);
    }
    EXPECT_GE(elapsed, 60ms);
  });
}

TEST(GeocomClient, FragmentedAndBatchedReplies) {
  asio::io_context io;
  scripted_peer peer(io, [](const seen_request& r) {
    std::vector<step> steps;
    if (r.parsed.trid == 0) {
      const std::string wire = encode_reply({0, r.parsed.trid, 0, {"15"}});
      for (char c : wire) steps.push_back(step{std::string(1, c), 2ms});
    } else {
      // An unrelated stale reply, then garbage, then ours, in one write.
      steps.push_back(
          step{"%R1P,0,99:0\r\nnoise\r\n" + encode_reply({0, r.parsed.trid, 0, {"7"}})});
    }
    return steps;
  });
  geocom_client client(io.get_executor(), loopback(peer.port()));
  run(io, client, [&]() -> asio::awaitable<void> {
    auto a = co_await client.call(com_get_double_precision_request(), 2s);
    EXPECT_TRUE(a);
    if (a) {
      EXPECT_EQ(parse_com_get_double_precision(a->message)->digits, 15);
    }
    auto b = co_await client.call(com_get_double_precision_request(), 2s);
    EXPECT_TRUE(b);
    if (b) {
      EXPECT_EQ(parse_com_get_double_precision(b->message)->digits, 7);
    }
    EXPECT_EQ(client.stale_discarded(), 1u);
  });
}

TEST(GeocomClient, CrcOnTheWire) {
  asio::io_context io;
  bool corrupt = false;
  scripted_peer peer(io, [&](const seen_request& r) {
    // The peer framed and parsed the request, which checked its CRC field.
    std::string wire = encode_reply({0, r.parsed.trid, 0, {"1"}}, true);
    if (corrupt) wire[wire.find(':') + 1] = '5';  // rc 0 becomes 5: the CRC no longer matches
    return std::vector<step>{step{wire}};
  });
  config c = loopback(peer.port());
  c.crc = true;
  geocom_client client(io.get_executor(), c);
  run(io, client, [&]() -> asio::awaitable<void> {
    auto good = co_await client.call(aus_get_user_lock_state_request(), 1s);
    EXPECT_TRUE(good);
    corrupt = true;
    auto bad = co_await client.call(com_null_proc_request(), 200ms);
    EXPECT_FALSE(bad);
    if (!bad) {
      EXPECT_EQ(bad.error(), client_errc::timeout);
    }
    EXPECT_EQ(client.lines_rejected(), 1u);
  });
  ASSERT_EQ(peer.requests().size(), 2u);
  const std::string expected = "%R1Q,18008,0," + std::to_string(crc16_arc("%R1Q,18008,0:")) + ":";
  EXPECT_EQ(peer.requests()[0].wire, expected);
}

TEST(GeocomClient, ConcurrentCallsAreQueuedOneInFlight) {
  asio::io_context io;
  int outstanding = 0;
  int worst = 0;
  scripted_peer peer(io, [&](const seen_request& r) {
    worst = std::max(worst, ++outstanding);
    step s = answer(r.parsed, 0);
    s.delay = 20ms;
    outstanding = 0;  // answered before the peer reads the next request
    return std::vector<step>{s};
  });
  geocom_client client(io.get_executor(), loopback(peer.port()));
  int finished = 0;
  for (int i = 0; i < 3; ++i) {
    asio::co_spawn(
        client.get_executor(),
        [&]() -> asio::awaitable<void> {
          auto r = co_await client.call(com_null_proc_request(), 2s);
          EXPECT_TRUE(r);
          if (++finished == 3) io.stop();
        },
        asio::detached);
  }
  io.run_for(10s);
  EXPECT_EQ(finished, 3);
  ASSERT_EQ(peer.requests().size(), 3u);
  EXPECT_EQ(peer.requests()[0].parsed.trid, 0);
  EXPECT_EQ(peer.requests()[1].parsed.trid, 1);
  EXPECT_EQ(peer.requests()[2].parsed.trid, 2);
  EXPECT_EQ(worst, 1);
}

TEST(GeocomClient, TridsWrapAt32767) {
  asio::io_context io;
  scripted_peer peer(io,
                     [](const seen_request& r) { return std::vector<step>{answer(r.parsed, 0)}; });
  geocom_client client(io.get_executor(), loopback(peer.port()));
  run(io, client, [&]() -> asio::awaitable<void> {
    client.set_next_trid(max_trid - 2);
    for (int i = 0; i < 3; ++i) {
      auto r = co_await client.call(com_null_proc_request(), 1s);
      if (!r) {
        ADD_FAILURE() << "call " << i << ": " << r.error().message();
        co_return;
      }
    }
    EXPECT_EQ(client.last_trid(), max_trid);
    auto wrapped = co_await client.call(com_null_proc_request(), 1s);
    EXPECT_TRUE(wrapped);
    if (wrapped) {
      EXPECT_EQ(wrapped->message.trid, 0);
    }
  });
  ASSERT_EQ(peer.requests().size(), 4u);
  EXPECT_EQ(peer.requests()[0].wire, "%R1Q,0,32765:");
  EXPECT_EQ(peer.requests()[2].wire, "%R1Q,0,32767:");
  EXPECT_EQ(peer.requests()[3].wire, "%R1Q,0,0:");
}

// The serial transport, on a pseudo-terminal: the test plays the instrument on the master side.
TEST(GeocomClient, SerialPortOverPty) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string slave = ptsname(master);

  asio::io_context io;
  asio::posix::stream_descriptor instrument(io, master);
  config c;
  c.kind = transport::serial;
  c.device = slave;
  c.baud = 19200;
  c.parity_mode = parity::even;
  c.reconnect_attempts = 1;
  geocom_client client(io.get_executor(), c);
  std::string received;
  asio::co_spawn(
      io,
      [&]() -> asio::awaitable<void> {
        line_framer framer;
        std::array<char, 256> buffer{};
        while (true) {
          auto [ec, n] = co_await instrument.async_read_some(asio::buffer(buffer),
                                                             asio::as_tuple(asio::use_awaitable));
          if (ec) co_return;
          framer.feed(std::string_view(buffer.data(), n));
          if (auto line = framer.next(); line && *line) {
            received = **line;
            auto req = parse_request(received);
            const std::string wire = encode_reply({0, req->trid, 0, {"23.5"}});
            co_await asio::async_write(instrument, asio::buffer(wire),
                                       asio::as_tuple(asio::use_awaitable));
          }
        }
      },
      asio::detached);
  run(io, client, [&]() -> asio::awaitable<void> {
    EXPECT_TRUE(co_await client.connect());
    auto r = co_await client.call(csv_get_int_temp_request(), 2s);
    EXPECT_TRUE(r);
    if (r) {
      EXPECT_EQ(parse_csv_get_int_temp(r->message)->celsius, 23.5);
    }
  });
  EXPECT_EQ(received, "%R1Q,5011,0:");
}

TEST(GeocomClient, SerialDeviceMissingIsConnectFailed) {
  asio::io_context io;
  config c;
  c.kind = transport::serial;
  c.device = "/nonexistent/ttyGEOCOM";
  geocom_client client(io.get_executor(), c);
  run(io, client, [&]() -> asio::awaitable<void> {
    auto r = co_await client.connect();
    EXPECT_FALSE(r);
    if (!r) {
      EXPECT_EQ(r.error(), client_errc::connect_failed);
    }
  });
}

}  // namespace
}  // namespace gyrorts::geocom

// limits_test.cpp: body, header, request-time and connection limits; malformed HTTP; shutdown.
#include "tests/api/test_harness.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/write.hpp>

#include <gtest/gtest.h>

namespace gyrorts::api::testing {
namespace {

namespace asio = boost::asio;
namespace http = boost::beast::http;
using asio::ip::tcp;
using http::verb;

// Reads until the server closes; true when it did within `limit`.
bool closed_by_server(tcp::socket& socket, std::chrono::milliseconds limit) {
  asio::io_context& io = static_cast<asio::io_context&>(socket.get_executor().context());
  std::array<char, 4096> buf{};
  bool closed = false;
  std::function<void()> read_more = [&] {
    socket.async_read_some(asio::buffer(buf), [&](boost::system::error_code ec, std::size_t) {
      if (ec) {
        closed = true;
      } else {
        read_more();
      }
    });
  };
  read_more();
  io.restart();
  io.run_for(limit);
  if (!closed) {
    boost::system::error_code ignored;
    socket.cancel(ignored);
    io.restart();
    io.run();
  }
  return closed;
}

TEST(limits, body_over_the_limit_is_413) {
  running_server server;
  const std::string big(test_config().max_body_bytes + 1, ' ');
  auto r = http_call(server.port(), verb::put, "/api/v1/targets", operator_token, big);
  EXPECT_EQ(r.status, 413u);
  EXPECT_EQ(r.error_code(), "too_large");
  // Just under the limit is parsed (and refused for its content, not its size).
  const std::string fits = "[" + std::string(test_config().max_body_bytes - 2, ' ') + "]";
  EXPECT_EQ(http_call(server.port(), verb::put, "/api/v1/targets", operator_token, fits).status,
            200u);
}

TEST(limits, header_over_the_limit_is_431) {
  running_server server;
  http_client client(server.port());
  const std::string request = "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nX-Filler: " +
                              std::string(test_config().max_header_bytes, 'a') + "\r\n\r\n";
  EXPECT_EQ(client.raw(request), 431u);
}

TEST(limits, malformed_http_is_400) {
  running_server server;
  http_client client(server.port());
  EXPECT_EQ(client.raw("GET /api/v1/health HTTP/9.9\r\n\r\n"), 400u);
  EXPECT_EQ(client.raw("GET /api/v1/health HTTP/1.1\r\nContent-Length: x\r\n\r\n"), 400u);
  EXPECT_EQ(client.raw("NOT A REQUEST\r\n\r\n"), 400u);
  EXPECT_EQ(client.raw("GET api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n"), 400u);
  EXPECT_EQ(http_call(server.port(), verb::get, "/api/v1/health").status, 200u);  // still serving
}

TEST(limits, expect_100_continue_is_answered_before_the_body) {
  running_server server;
  asio::io_context io;
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  const std::string body = R"([{"id":"t7"}])";
  asio::write(socket,
              asio::buffer("PUT /api/v1/targets HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                           std::string(operator_token) + "\r\nContent-Length: " +
                           std::to_string(body.size()) + "\r\nExpect: 100-continue\r\n\r\n"));
  std::string got;
  asio::read_until(socket, asio::dynamic_buffer(got), "\r\n\r\n");
  EXPECT_EQ(got.substr(0, 25), "HTTP/1.1 100 Continue\r\n\r\n");
  got.erase(0, got.find("\r\n\r\n") + 4);
  asio::write(socket, asio::buffer(body));
  asio::read_until(socket, asio::dynamic_buffer(got), "\r\n\r\n");
  EXPECT_EQ(got.substr(0, 15), "HTTP/1.1 200 OK");
  EXPECT_EQ(server.backend().targets(), nlohmann::json::parse(body));
}

TEST(limits, a_request_that_takes_too_long_is_cut_off) {
  server_config config = test_config();
  config.request_timeout = std::chrono::milliseconds(300);
  running_server server(config);
  asio::io_context io;
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  asio::write(socket, asio::buffer(std::string("GET /api/v1/health HTTP/1.1\r\nHo")));
  EXPECT_TRUE(closed_by_server(socket, std::chrono::seconds(5)));
}

TEST(limits, connections_over_the_limit_get_503) {
  server_config config = test_config();
  config.max_connections = 2;
  running_server server(config);
  asio::io_context io;
  std::vector<tcp::socket> held;
  for (int i = 0; i < 2; ++i) {
    held.emplace_back(io);
    held.back().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  }
  // Let the server register both before the third arrives.
  for (int i = 0; i < 100 && server.api().counters().connections_open.load() < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  auto r = http_call(server.port(), verb::get, "/api/v1/health");
  EXPECT_EQ(r.status, 503u);
  EXPECT_EQ(r.error_code(), "busy");
  EXPECT_EQ(server.api().counters().connections_refused.load(), 1u);
  held.clear();
  for (int i = 0; i < 100 && server.api().counters().connections_open.load() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(http_call(server.port(), verb::get, "/api/v1/health").status, 200u);
}

TEST(limits, shutdown_closes_idle_keep_alive_connections_and_stops_accepting) {
  running_server server;
  asio::io_context io;
  tcp::socket idle(io);
  idle.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  for (int i = 0; i < 100 && server.api().counters().connections_open.load() < 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(server.api().counters().connections_open.load(), 1u);  // a registered connection
  const auto port = server.port();
  server.shutdown();
  EXPECT_TRUE(closed_by_server(idle, std::chrono::seconds(5)));
  tcp::socket late(io);
  boost::system::error_code ec;
  late.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port), ec);
  EXPECT_TRUE(ec.failed());
}

}  // namespace
}  // namespace gyrorts::api::testing

// scripted_peer.hpp: an in-process GeoCOM peer on 127.0.0.1 that answers requests from a script.
#pragma once

#include "drivers/geocom/codec.hpp"

#include <boost/asio/as_tuple.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/detached.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace gyrorts::geocom::testing {

// What the peer does for one request: write `bytes` after `delay`, then optionally hang up.
struct step {
  std::string bytes;
  std::chrono::milliseconds delay{0};
  bool hang_up = false;
};

// A received request and the connection (0, 1, ...) it came on.
struct seen_request {
  std::string wire;  // the line as framed (without CR LF)
  request parsed;
  int connection = 0;
};

using script = std::function<std::vector<step>(const seen_request&)>;

// The usual answer: rc 0 and `params`, echoing the trid.
inline step answer(const request& req, int rc, std::vector<std::string> params = {},
                   bool with_crc = false) {
  reply r;
  r.trid = req.trid;
  r.rc = rc;
  r.params = std::move(params);
  return step{encode_reply(r, with_crc)};
}

class scripted_peer {
 public:
  scripted_peer(boost::asio::io_context& io, script handler)
      : acceptor_(io, {boost::asio::ip::make_address("127.0.0.1"), 0}),
        handler_(std::move(handler)) {
    boost::asio::co_spawn(io, serve(), boost::asio::detached);
  }

  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  const std::vector<seen_request>& requests() const { return requests_; }
  int connections() const { return connections_; }
  void stop_listening() {
    boost::system::error_code ignored;
    acceptor_.close(ignored);
  }

 private:
  boost::asio::awaitable<void> serve() {
    constexpr auto use_tuple = boost::asio::as_tuple(boost::asio::use_awaitable);
    while (acceptor_.is_open()) {
      auto [ec, socket] = co_await acceptor_.async_accept(use_tuple);
      if (ec) co_return;
      const int index = connections_++;
      line_framer framer;
      std::array<char, 1024> buffer{};
      bool open = true;
      while (open) {
        auto [read_error, n] =
            co_await socket.async_read_some(boost::asio::buffer(buffer), use_tuple);
        if (read_error) break;
        framer.feed(std::string_view(buffer.data(), n));
        while (auto line = framer.next()) {
          if (!*line) continue;
          auto parsed = parse_request(**line);
          if (!parsed) continue;
          requests_.push_back({**line, *parsed, index});
          for (const step& s : handler_(requests_.back())) {
            if (s.delay.count() > 0) {
              boost::asio::steady_timer timer(socket.get_executor(), s.delay);
              co_await timer.async_wait(use_tuple);
            }
            if (!s.bytes.empty()) {
              co_await boost::asio::async_write(socket, boost::asio::buffer(s.bytes), use_tuple);
            }
            if (s.hang_up) {
              boost::system::error_code ignored;
              socket.shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
              socket.close(ignored);
              open = false;
              break;
            }
          }
          if (!open) break;
        }
      }
    }
  }

  boost::asio::ip::tcp::acceptor acceptor_;
  script handler_;
  std::vector<seen_request> requests_;
  int connections_ = 0;
};

}  // namespace gyrorts::geocom::testing

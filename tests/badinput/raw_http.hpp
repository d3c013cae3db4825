// raw_http.hpp: a keep-alive HTTP/1.1 client that sends requests as raw bytes (so that they may be
// malformed) and parses the answer with Beast, every step bounded by a timeout.
#pragma once

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <chrono>
#include <optional>
#include <string>

namespace gyrorts::badinput {

struct raw_answer {
  int status = 0;  // 0: no answer (the connection closed or the time ran out)
  bool timed_out = false;
  std::string content_type;
  std::string body;
  std::string error;  // why there was no answer
};

class raw_http {
 public:
  explicit raw_http(std::uint16_t port) : port_(port) {}

  // Sends `bytes` and reads one answer. A reused connection that the server had closed (its idle
  // timeout) is reopened once and the request sent again.
  raw_answer exchange(const std::string& bytes, bool head,
                      std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const bool reused = stream_.has_value();
    raw_answer a = once(bytes, head, timeout);
    if (a.status == 0 && !a.timed_out && reused && !received_any_) {
      close();
      a = once(bytes, head, timeout);
    }
    return a;
  }

  // Sends `bytes` and reads whatever comes back until the server closes the connection; false
  // when it is still open after `timeout`.
  bool send_and_expect_close(const std::string& bytes, std::chrono::milliseconds timeout,
                             std::string* received = nullptr) {
    namespace beast = boost::beast;
    connect();
    bool closed = false;
    stream_->expires_after(timeout);
    beast::error_code ec;
    boost::asio::async_write(*stream_, boost::asio::buffer(bytes),
                             [&](beast::error_code e, std::size_t) { ec = e; });
    run();
    if (ec) {
      close();
      return true;  // the server closed before taking all of it
    }
    std::string got;
    char chunk[4096];
    for (;;) {
      std::size_t n = 0;
      stream_->async_read_some(boost::asio::buffer(chunk), [&](beast::error_code e, std::size_t k) {
        ec = e;
        n = k;
      });
      run();
      got.append(chunk, n);
      if (ec) {
        closed = ec != beast::error::timeout;
        break;
      }
    }
    if (received) *received = std::move(got);
    close();
    return closed;
  }

  // Sends `bytes` (a WebSocket upgrade) and reads the answer, leaving the connection open after a
  // 101 Switching Protocols for `send_and_expect_close`.
  raw_answer upgrade(const std::string& bytes, std::chrono::milliseconds timeout) {
    return once(bytes, false, timeout, /*keep=*/true);
  }

  void close() {
    if (stream_) {
      boost::beast::error_code ignored;
      stream_->socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
      stream_->socket().close(ignored);
    }
    stream_.reset();
    buffer_.clear();
  }

 private:
  void run() {
    io_.restart();
    io_.run();
  }

  void connect() {
    if (stream_) return;
    stream_.emplace(io_);
    buffer_.clear();
    stream_->expires_after(std::chrono::seconds(10));
    boost::beast::error_code ec;
    stream_->async_connect({boost::asio::ip::make_address("127.0.0.1"), port_},
                           [&](boost::beast::error_code e) { ec = e; });
    run();
    if (ec) throw boost::system::system_error(ec, "connect");
  }

  raw_answer once(const std::string& bytes, bool head, std::chrono::milliseconds timeout,
                  bool keep = false) {
    namespace beast = boost::beast;
    namespace http = beast::http;
    connect();
    raw_answer a;
    received_any_ = false;
    stream_->expires_after(timeout);
    beast::error_code ec;
    boost::asio::async_write(*stream_, boost::asio::buffer(bytes),
                             [&](beast::error_code e, std::size_t) { ec = e; });
    run();
    // A write error may still leave an answer to read (the server refused early and closed).
    http::response_parser<http::string_body> parser;
    parser.body_limit(std::uint64_t{1} << 30);
    parser.header_limit(1u << 20);
    parser.skip(head);
    beast::error_code read_ec;
    http::async_read(*stream_, buffer_, parser,
                     [&](beast::error_code e, std::size_t) { read_ec = e; });
    run();
    if (read_ec) {
      a.timed_out = read_ec == beast::error::timeout;
      a.error = read_ec.message() + (ec ? " (write: " + ec.message() + ")" : "");
      received_any_ = buffer_.size() > 0;
      close();
      return a;
    }
    auto res = parser.release();
    if (res.result() == http::status::continue_) {
      // Expect: 100-continue: the final answer follows.
      http::response_parser<http::string_body> final_parser;
      final_parser.body_limit(std::uint64_t{1} << 30);
      final_parser.skip(head);
      http::async_read(*stream_, buffer_, final_parser,
                       [&](beast::error_code e, std::size_t) { read_ec = e; });
      run();
      if (read_ec) {
        a.timed_out = read_ec == beast::error::timeout;
        a.error = "after 100 Continue: " + read_ec.message();
        close();
        return a;
      }
      res = final_parser.release();
    }
    a.status = static_cast<int>(res.result_int());
    a.content_type = std::string(res[http::field::content_type]);
    a.body = std::move(res.body());
    if (!keep && (!res.keep_alive() || ec)) close();
    return a;
  }

  boost::asio::io_context io_;
  std::uint16_t port_;
  std::optional<boost::beast::tcp_stream> stream_;
  boost::beast::flat_buffer buffer_;
  bool received_any_ = false;
};

}  // namespace gyrorts::badinput

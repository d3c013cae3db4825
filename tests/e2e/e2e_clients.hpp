// e2e_clients.hpp: what the end-to-end tests observe with: HTTP with timeouts, a WebSocket stream
// reader on its own thread, and the rows PostgreSQL holds (libpqxx directly).
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>
#include <pqxx/pqxx>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace gyrorts::e2e {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using json = nlohmann::json;

struct reply {
  int status = 0;  // 0: no answer (refused, timed out)
  std::string body;
  json doc() const { return json::parse(body, nullptr, false); }
  std::string error_code() const {
    const auto j = doc();
    return j.is_object() && j.contains("error") ? j["error"].value("code", "") : "";
  }
};

// One request on a fresh connection, bounded by `timeout`. `token` empty: no Authorization.
inline reply http_call(std::uint16_t port, http::verb method, const std::string& target,
                       const std::string& token = {}, const std::string& body = {},
                       std::chrono::seconds timeout = std::chrono::seconds(15)) {
  boost::asio::io_context io;
  beast::tcp_stream stream(io);
  beast::error_code ec;
  stream.expires_after(timeout);
  stream.connect({boost::asio::ip::make_address("127.0.0.1"), port}, ec);
  if (ec) return {};
  http::request<http::string_body> req{method, target, 11};
  req.set(http::field::host, "127.0.0.1");
  if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
  if (!body.empty()) {
    req.set(http::field::content_type, "application/json");
    req.body() = body;
  }
  req.prepare_payload();
  http::write(stream, req, ec);
  if (ec) return {};
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(256 * 1024 * 1024);
  http::read(stream, buffer, parser, ec);
  if (ec) return {};
  stream.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
  return {static_cast<int>(parser.get().result_int()), parser.get().body()};
}

inline reply http_get(std::uint16_t port, const std::string& target,
                      const std::string& token = {}) {
  return http_call(port, http::verb::get, target, token);
}
inline reply http_post(std::uint16_t port, const std::string& target, const std::string& body,
                       const std::string& token = {}) {
  return http_call(port, http::verb::post, target, token, body);
}

// A WebSocket client reading every message into memory on its own thread. `paused`: it upgrades
// and then does not read until resume() (a slow client; use a small `receive_buffer`).
struct ws_options {
  std::string bearer;
  int receive_buffer = 0;
  bool paused = false;
};

class ws_stream {
 public:
  ws_stream(std::uint16_t port, const std::string& target, const ws_options& o = ws_options())
      : ws_(io_), guard_(io_.get_executor()) {
    auto& socket = beast::get_lowest_layer(ws_).socket();
    socket.open(boost::asio::ip::tcp::v4());
    if (o.receive_buffer > 0)
      socket.set_option(boost::asio::socket_base::receive_buffer_size(o.receive_buffer));
    beast::error_code ec;
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(15));
    beast::get_lowest_layer(ws_).connect({boost::asio::ip::make_address("127.0.0.1"), port}, ec);
    if (ec) return;
    if (!o.bearer.empty())
      ws_.set_option(websocket::stream_base::decorator([b = o.bearer](websocket::request_type& r) {
        r.set(http::field::authorization, "Bearer " + b);
      }));
    ws_.read_message_max(16 * 1024 * 1024);
    websocket::response_type res;
    ws_.handshake(res, "127.0.0.1", target, ec);
    status_ = res.result_int();
    beast::get_lowest_layer(ws_).expires_never();
    if (ec || status_ != 101) return;
    open_ = true;
    if (!o.paused) boost::asio::post(io_, [this] { read_next(); });
    thread_ = std::thread([this] { io_.run(); });
  }
  ~ws_stream() {
    if (thread_.joinable()) {
      boost::asio::post(io_, [this] {
        beast::error_code ec;
        beast::get_lowest_layer(ws_).socket().close(ec);
      });
      guard_.reset();
      thread_.join();
    }
  }
  ws_stream(const ws_stream&) = delete;
  ws_stream& operator=(const ws_stream&) = delete;

  unsigned handshake_status() const { return status_; }
  bool upgraded() const { return open_; }
  void resume() {
    boost::asio::post(io_, [this] { read_next(); });
  }
  std::vector<json> messages() {
    std::lock_guard lock(m_);
    return messages_;
  }
  bool closed() {
    std::lock_guard lock(m_);
    return closed_;
  }
  // The close code of a close frame received (0: none; the connection may have been cut).
  int close_code() {
    std::lock_guard lock(m_);
    return close_code_;
  }
  bool wait_for(const std::function<bool(const std::vector<json>&)>& done,
                std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return done(messages_); });
  }
  bool wait_closed(std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return closed_; });
  }

 private:
  void read_next() {
    ws_.async_read(buffer_, [this](beast::error_code ec, std::size_t) {
      std::lock_guard lock(m_);
      if (ec) {
        closed_ = true;
        if (ec == websocket::error::closed) close_code_ = ws_.reason().code;
        cv_.notify_all();
        return;
      }
      messages_.push_back(json::parse(beast::buffers_to_string(buffer_.data()), nullptr, false));
      buffer_.consume(buffer_.size());
      cv_.notify_all();
      boost::asio::post(io_, [this] { read_next(); });
    });
  }

  boost::asio::io_context io_;
  websocket::stream<beast::tcp_stream> ws_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> guard_;
  beast::flat_buffer buffer_;
  std::thread thread_;
  unsigned status_ = 0;
  bool open_ = false;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<json> messages_;
  bool closed_ = false;
  int close_code_ = 0;
};

// The fix messages of `station` in a message list, in arrival order.
inline std::vector<json> fixes_of(const std::vector<json>& messages, const std::string& station) {
  std::vector<json> out;
  for (const auto& m : messages)
    if (m.is_object() && m.value("type", "") == "fix" && m.value("station", "") == station)
      out.push_back(m);
  return out;
}
inline std::vector<std::int64_t> seqs_of(const std::vector<json>& fixes) {
  std::vector<std::int64_t> out;
  for (const auto& f : fixes) out.push_back(f.at("seq").get<std::int64_t>());
  return out;
}
// The state messages of `station`: the states in order.
inline std::vector<std::string> states_of(const std::vector<json>& messages,
                                          const std::string& station) {
  std::vector<std::string> out;
  for (const auto& m : messages)
    if (m.is_object() && m.value("type", "") == "state" && m.value("station", "") == station)
      out.push_back(m.value("state", ""));
  return out;
}

// A stored fix, as PostgreSQL holds it.
struct db_fix {
  std::int64_t seq = 0;
  std::int64_t measured_us = 0;  // microseconds since the epoch
  std::int64_t setup_id = 0;
  double northing = 0, easting = 0, height = 0;
  double slope = 0;  // the served slope distance (joins a fix to the simulator's truth log)
};

// Every fix of `station`, by seq.
inline std::vector<db_fix> db_fixes(const std::string& url, const std::string& station) {
  pqxx::connection c(url);
  pqxx::nontransaction tx(c);
  std::vector<db_fix> out;
  for (const auto& r : tx.exec_params(
           "SELECT seq, (extract(epoch FROM measured_at) * 1000000)::bigint, setup_id, northing, "
           "easting, height, slope FROM fixes WHERE station = $1 ORDER BY seq",
           station))
    out.push_back({r[0].as<std::int64_t>(), r[1].as<std::int64_t>(), r[2].as<std::int64_t>(),
                   r[3].as<double>(), r[4].as<double>(), r[5].as<double>(), r[6].as<double>()});
  return out;
}

// One value of a query with the station as $1.
inline std::int64_t db_count(const std::string& url, const std::string& sql,
                             const std::string& station) {
  pqxx::connection c(url);
  pqxx::nontransaction tx(c);
  return tx.exec_params1(sql, station)[0].as<std::int64_t>();
}

// The seqs in [1, max] that `rows` miss, and those it holds more than once.
struct seq_audit {
  std::int64_t max = 0;
  std::vector<std::int64_t> missing, repeated;
};
inline seq_audit audit(const std::vector<db_fix>& rows) {
  seq_audit a;
  std::int64_t expect = 1;
  for (const auto& r : rows) {
    if (r.seq < expect) {
      a.repeated.push_back(r.seq);
      continue;
    }
    for (; expect < r.seq; ++expect) a.missing.push_back(expect);
    expect = r.seq + 1;
    a.max = r.seq;
  }
  return a;
}

}  // namespace gyrorts::e2e

// test_harness.cpp: server start/stop on two io threads; blocking Beast clients with timeouts.
#include "tests/api/test_harness.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/connect.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/use_future.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/error.hpp>

#include <gtest/gtest.h>

namespace gyrorts::api::testing {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using asio::ip::tcp;

server_config test_config() {
  server_config c;
  c.address = "127.0.0.1";
  c.port = 0;
  c.max_connections = 64;
  c.max_header_bytes = 8 * 1024;
  c.max_body_bytes = 64 * 1024;
  c.request_timeout = std::chrono::seconds(5);
  c.idle_timeout = std::chrono::seconds(5);
  c.handler_timeout = std::chrono::seconds(5);
  c.stream_write_timeout = std::chrono::seconds(20);
  c.tokens = {{viewer_token, role::viewer, "ana"}, {operator_token, role::operator_, "olga"}};
  c.allow_anonymous_reads = false;
  c.dashboard_dir = std::string(GYRORTS_SOURCE_DIR) + "/api/dashboard";
  return c;
}

running_server::running_server(server_config config, service::hub_options hub)
    : backend_(std::make_unique<memory_backend>(hub)) {
  config.log = [m = log_mutex_, l = log_](std::string_view line) {
    const std::lock_guard lock(*m);
    l->emplace_back(line);
  };
  server_ = std::make_unique<server>(io_, std::move(config), *backend_);
  server_->start();
  port_ = server_->local_endpoint().port();
  for (int i = 0; i < 2; ++i)
    threads_.emplace_back([this] {
      auto guard = asio::make_work_guard(io_);
      io_.run();
    });
}

void running_server::shutdown() {
  if (stopped_) return;
  stopped_ = true;
  auto done = asio::co_spawn(io_, server_->shutdown(std::chrono::seconds(2)), asio::use_future);
  done.get();
  io_.stop();
  for (auto& t : threads_) t.join();
}

running_server::~running_server() {
  shutdown();
}

std::vector<std::string> running_server::log_lines() {
  const std::lock_guard lock(*log_mutex_);
  return *log_;
}

nlohmann::json http_reply::json() const {
  auto j = nlohmann::json::parse(body, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << "not JSON: " << body.substr(0, 200);
  return j;
}

std::string http_reply::error_code() const {
  const auto j = nlohmann::json::parse(body, nullptr, false);
  if (j.is_discarded() || !j.contains("error")) return "";
  return j["error"].value("code", "");
}

namespace {

http::request<http::string_body> make_request(http::verb method, const std::string& target,
                                              const std::string& token, const std::string& body) {
  http::request<http::string_body> req{method, target, 11};
  req.set(http::field::host, "127.0.0.1");
  if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
  if (!body.empty() || method == http::verb::post || method == http::verb::put) {
    req.set(http::field::content_type, "application/json");
    req.body() = body;
  }
  req.prepare_payload();
  return req;
}

http_reply to_reply(http::response<http::string_body>& res) {
  http_reply r;
  r.status = res.result_int();
  for (const auto& f : res) r.headers.insert(f.name_string(), f.value());
  r.body = std::move(res.body());
  return r;
}

}  // namespace

http_reply http_call(std::uint16_t port, http::verb method, const std::string& target,
                     const std::string& token, const std::string& body) {
  http_client client(port);
  return client.call(method, target, token, body);
}

http_client::http_client(std::uint16_t port) : port_(port) {}

void http_client::connect() {
  stream_.emplace(io_);
  stream_->expires_after(std::chrono::seconds(10));
  stream_->connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port_));
}

http_reply http_client::call(http::verb method, const std::string& target, const std::string& token,
                             const std::string& body) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (!stream_) connect();
    auto req = make_request(method, target, token, body);
    beast::error_code ec;
    http::write(*stream_, req, ec);
    if (!ec) {
      beast::flat_buffer buffer;
      http::response_parser<http::string_body> parser;
      parser.body_limit(64 * 1024 * 1024);
      if (method == http::verb::head) parser.skip(true);
      http::read(*stream_, buffer, parser, ec);
      if (!ec) {
        auto res = parser.release();
        if (!res.keep_alive()) stream_.reset();
        return to_reply(res);
      }
    }
    stream_.reset();  // the server closed a kept-alive connection: once more on a new one
  }
  ADD_FAILURE() << "no reply to " << target;
  return {};
}

unsigned http_client::raw(const std::string& bytes) {
  stream_.reset();
  connect();
  beast::error_code ec;
  asio::write(stream_->socket(), asio::buffer(bytes), ec);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  stream_->expires_after(std::chrono::seconds(10));
  http::read(*stream_, buffer, parser, ec);
  stream_.reset();
  return ec ? 0 : parser.get().result_int();
}

ws_client::ws_client(std::uint16_t port, const std::string& target, const std::string& bearer,
                     int receive_buffer)
    : ws_(io_) {
  auto& socket = beast::get_lowest_layer(ws_).socket();
  socket.open(tcp::v4());
  if (receive_buffer > 0) socket.set_option(asio::socket_base::receive_buffer_size(receive_buffer));
  beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
  beast::get_lowest_layer(ws_).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  if (!bearer.empty()) {
    ws_.set_option(websocket::stream_base::decorator([bearer](websocket::request_type& req) {
      req.set(http::field::authorization, "Bearer " + bearer);
    }));
  }
  websocket::response_type res;
  beast::error_code ec;
  ws_.handshake(res, "127.0.0.1", target, ec);
  status_ = res.result_int();
  open_ = !ec && status_ == 101;
  beast::get_lowest_layer(ws_).expires_never();
}

std::optional<nlohmann::json> ws_client::read(std::chrono::milliseconds timeout) {
  if (!open_) return std::nullopt;
  beast::flat_buffer buffer;
  std::optional<beast::error_code> result;
  ws_.async_read(buffer, [&](beast::error_code ec, std::size_t) { result = ec; });
  io_.restart();
  io_.run_for(timeout);
  if (!result) {
    // Timed out: cancel the read and let it finish.
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().cancel(ignored);
    io_.restart();
    io_.run();
    open_ = false;
    return std::nullopt;
  }
  if (*result) {
    open_ = false;
    if (*result == websocket::error::closed) close_code_ = ws_.reason().code;
    return std::nullopt;
  }
  auto j = nlohmann::json::parse(beast::buffers_to_string(buffer.data()), nullptr, false);
  EXPECT_FALSE(j.is_discarded());
  return j;
}

void ws_client::close() {
  if (!open_) return;
  beast::error_code ec;
  beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(5));
  ws_.close(websocket::close_code::normal, ec);
  open_ = false;
}

}  // namespace gyrorts::api::testing

// http_connection.cpp: the per-connection coroutine: limits, timeouts, routing, auth, replies.
#include "api/connection.hpp"
#include "api/error_mapping.hpp"
#include "api/static_files.hpp"
#include "drivers/use_tuple.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/experimental/awaitable_operators.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/this_coro.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/core/string.hpp>
#include <boost/beast/http/empty_body.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include <exception>
#include <tuple>
#include <variant>

namespace gyrorts::api {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using asio::use_awaitable;

connection::connection(std::shared_ptr<server_state> state, std::uint64_t id,
                       asio::ip::tcp::socket socket)
    : state_(std::move(state)), id_(id), stream_(std::move(socket)) {}

void connection::stop() {
  asio::post(stream_.get_executor(), [self = shared_from_this()] {
    self->stopping_ = true;
    // The socket may be closed already (a request timeout closes it): no exception out of here.
    boost::system::error_code ignored;
    if (self->phase_ == phase::reading) self->stream_.socket().cancel(ignored);
    if (self->sub_) self->sub_->cancel();
  });
}

void connection::force_close() {
  asio::post(stream_.get_executor(), [self = shared_from_this()] {
    boost::system::error_code ignored;
    if (self->ws_) {
      beast::get_lowest_layer(*self->ws_).socket().close(ignored);
    } else {
      self->stream_.socket().close(ignored);
    }
    if (self->sub_) self->sub_->cancel();
  });
}

asio::awaitable<void> connection::run() {
  try {
    co_await serve_http();
  } catch (const std::exception& e) {
    state_->log(std::string("connection failed: ") + e.what());
  }
  phase_ = phase::done;
  state_->connection_ended(id_);
}

http_response connection::error_response(const http_request& req, unsigned status,
                                         std::string_view code, std::string_view message) {
  http_response res{static_cast<http::status>(status), req.version()};
  res.set(http::field::content_type, "application/json");
  res.body() =
      error_body(code, message).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return res;
}

asio::awaitable<void> connection::send_error_and_close(unsigned status, std::string_view code,
                                                       std::string_view message) {
  http_request req;
  req.version(11);
  http_response res = error_response(req, status, code, message);
  res.keep_alive(false);
  res.prepare_payload();
  state_->counters.count_response(status);
  stream_.expires_after(state_->config.request_timeout);
  co_await http::async_write(stream_, res, drivers::use_tuple);
  boost::system::error_code ignored;
  stream_.socket().shutdown(asio::ip::tcp::socket::shutdown_send, ignored);
}

asio::awaitable<void> connection::serve_http() {
  const server_config& cfg = state_->config;
  beast::flat_buffer buffer;
  for (;;) {
    phase_ = phase::reading;
    if (stopping_) co_return;
    if (buffer.size() == 0) {
      // Keep-alive: wait for the first byte of the next request with the idle timeout.
      stream_.expires_after(cfg.idle_timeout);
      auto [ec, n] = co_await stream_.async_read_some(buffer.prepare(4096), drivers::use_tuple);
      if (ec) co_return;
      buffer.commit(n);
    }
    http::request_parser<http::string_body> parser;
    parser.header_limit(static_cast<std::uint32_t>(cfg.max_header_bytes));
    parser.body_limit(cfg.max_body_bytes);
    stream_.expires_after(cfg.request_timeout);
    auto [ec, n] = co_await http::async_read_header(stream_, buffer, parser, drivers::use_tuple);
    if (!ec && !parser.is_done()) {
      // A client that asked may send the body only after "100 Continue" (curl does, > 1 KiB).
      if (beast::iequals(parser.get()[http::field::expect], "100-continue")) {
        http::response<http::empty_body> go_on{http::status::continue_, 11};
        std::tie(ec, n) = co_await http::async_write(stream_, go_on, drivers::use_tuple);
      }
      if (!ec)
        std::tie(ec, n) = co_await http::async_read(stream_, buffer, parser, drivers::use_tuple);
    }
    if (ec == http::error::body_limit) {
      co_await send_error_and_close(
          413, "too_large", "the body exceeds " + std::to_string(cfg.max_body_bytes) + " bytes");
      co_return;
    }
    if (ec == http::error::header_limit) {
      co_await send_error_and_close(
          431, "too_large",
          "the header exceeds " + std::to_string(cfg.max_header_bytes) + " bytes");
      co_return;
    }
    if (ec && ec.category() == http::make_error_code(http::error::bad_target).category() &&
        ec != http::error::end_of_stream && ec != http::error::partial_message) {
      co_await send_error_and_close(400, "malformed", "malformed HTTP request: " + ec.message());
      co_return;
    }
    if (ec) co_return;  // closed, timed out or cancelled

    phase_ = phase::handling;
    http_request req = parser.release();
    bool upgraded = false;
    http_response res = co_await respond(req, upgraded);
    if (upgraded) co_return;  // the stream ran on this connection and is over
    const bool keep = req.keep_alive() && !stopping_ && !state_->stopping.load();
    res.keep_alive(keep);
    res.set(http::field::server, "gyrorts");
    res.prepare_payload();
    if (req.method() == http::verb::head) {
      // The length of what GET would send, and no body.
      const auto size = res.body().size();
      res.body().clear();
      res.content_length(size);
    }
    state_->counters.count_response(res.result_int());
    stream_.expires_after(cfg.request_timeout);
    auto [wec, wn] = co_await http::async_write(stream_, res, drivers::use_tuple);
    if (wec) co_return;
    if (!keep) {
      boost::system::error_code ignored;
      stream_.socket().shutdown(asio::ip::tcp::socket::shutdown_send, ignored);
      co_return;
    }
  }
}

asio::awaitable<http_response> connection::respond(const http_request& req, bool& upgraded) {
  auto target = parse_request_target(req.target());
  if (!target) co_return error_response(req, 400, "malformed", target.error().message);
  const auto& seg = target->segments;
  if (seg.size() >= 2 && seg[0] == "api" && seg[1] == "v1") {
    co_return co_await respond_api(req, *target, upgraded);
  }
  co_return respond_static(req, *target);
}

asio::awaitable<http_response> connection::respond_api(const http_request& req,
                                                       const request_target& target,
                                                       bool& upgraded) {
  using namespace asio::experimental::awaitable_operators;
  // segments: "api", "v1", ...
  const std::span<const std::string> below(target.segments.data() + 2, target.segments.size() - 2);
  route_match match = match_route(req.method(), below);
  if (match.found == nullptr) {
    if (!match.allowed.empty()) {
      http_response res =
          error_response(req, 405, "method_not_allowed",
                         "method " + std::string(req.method_string()) + " is not allowed here");
      std::string allow;
      for (const auto v : match.allowed) {
        if (!allow.empty()) allow += ", ";
        allow += std::string(http::to_string(v));
      }
      res.set(http::field::allow, allow);
      co_return res;
    }
    co_return error_response(req, 404, "not_found", "no such route: " + target.path);
  }

  const bool is_stream = match.found->handler == nullptr;
  if (is_stream && !boost::beast::websocket::is_upgrade(req)) {
    co_return error_response(req, 426, "upgrade_required",
                             "the stream is a WebSocket: send an Upgrade request");
  }
  if (is_stream) {
    // What Beast's accept would refuse with a plain-text body, refused here with the JSON error.
    const auto key = req.find(http::field::sec_websocket_key);
    if (req.find(http::field::host) == req.end() || key == req.end() || key->value().size() > 24) {
      co_return error_response(req, 400, "malformed",
                               "the WebSocket upgrade needs Host and a Sec-WebSocket-Key");
    }
    if (req[http::field::sec_websocket_version] != "13") {
      http_response res = error_response(req, 426, "upgrade_required",
                                         "the stream speaks WebSocket version 13 only");
      res.set(http::field::sec_websocket_version, "13");
      co_return res;
    }
  }
  // The access_token query parameter is accepted on the WebSocket upgrade only.
  const std::string_view query_token =
      is_stream ? target.query.get("access_token").value_or("") : std::string_view{};
  auto who =
      authorize(state_->config, match.found->needed, req[http::field::authorization], query_token);
  if (!who) {
    const http_error e = to_http(who.error());
    http_response res = error_response(req, e.status, e.code, e.message);
    if (e.status == 401) res.set(http::field::www_authenticate, "Bearer realm=\"gyrorts\"");
    co_return res;
  }
  if (is_stream) {
    upgraded = true;
    co_await serve_stream(req, target, *who);
    co_return http_response{};
  }

  request_context ctx{state_->service,
                      state_->config,
                      state_->counters,
                      target,
                      req.body(),
                      std::move(match.params),
                      *who};
  service::result<api_response> result = service::failure{};
  try {
    asio::steady_timer timer(co_await asio::this_coro::executor, state_->config.handler_timeout);
    auto outcome = co_await (match.found->handler(ctx) || timer.async_wait(use_awaitable));
    if (outcome.index() == 0) {
      result = std::move(std::get<0>(outcome));
    } else {
      result = service::failure{service::errc::busy, "the service did not answer in time"};
    }
  } catch (const std::exception& e) {
    state_->log(std::string(match.found->operation_id) + " failed: " + e.what());
    co_return error_response(req, 500, "internal", "internal error");
  }
  if (!result) {
    const http_error e = to_http(result.error());
    if (e.status >= 500) state_->log(std::string(match.found->operation_id) + ": " + e.message);
    co_return error_response(req, e.status, e.code, e.message);
  }
  http_response res{static_cast<http::status>(result->status), req.version()};
  res.set(http::field::content_type, result->content_type);
  res.set(http::field::cache_control, "no-store");
  res.body() = std::move(result->body);
  co_return res;
}

http_response connection::respond_static(const http_request& req, const request_target& target) {
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    http_response res = error_response(req, 405, "method_not_allowed", "only GET and HEAD here");
    res.set(http::field::allow, "GET, HEAD");
    return res;
  }
  auto file = load_static_file(state_->config.dashboard_dir, target.path);
  if (!file) return error_response(req, 404, "not_found", "no such file");
  http_response res{http::status::ok, req.version()};
  res.set(http::field::content_type, file->content_type);
  res.set("X-Content-Type-Options", "nosniff");
  res.body() = std::move(file->body);
  return res;
}

}  // namespace gyrorts::api

// control_server.cpp: Beast HTTP sessions (keep-alive, bounded body, idle timeout).
#include "drivers/sim/control_server.hpp"

#include "drivers/sim/control_routes.hpp"
#include "drivers/spawn_log.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/redirect_error.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <chrono>

namespace gyrorts::sim {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using asio::ip::tcp;

control_server::control_server(asio::io_context& io, const tcp::endpoint& at, simulator& sim)
    : io_(io), acceptor_(io), sim_(sim) {
  acceptor_.open(at.protocol());
  acceptor_.set_option(tcp::acceptor::reuse_address(true));
  acceptor_.bind(at);
  acceptor_.listen();
}

std::uint16_t control_server::port() const {
  return acceptor_.local_endpoint().port();
}

void control_server::start() {
  asio::co_spawn(io_, accept_loop(), drivers::log_exception("gyrorts-sim: control accept"));
}

void control_server::stop() {
  boost::system::error_code ignored;
  acceptor_.close(ignored);
}

asio::awaitable<void> control_server::accept_loop() {
  for (;;) {
    boost::system::error_code ec;
    tcp::socket socket =
        co_await acceptor_.async_accept(asio::redirect_error(asio::use_awaitable, ec));
    if (ec) {
      if (ec == asio::error::operation_aborted || !acceptor_.is_open()) co_return;
      continue;
    }
    asio::co_spawn(io_, session(std::move(socket)),
                   drivers::log_exception("gyrorts-sim: control session"));
  }
}

asio::awaitable<void> control_server::session(tcp::socket socket) {
  beast::tcp_stream stream(std::move(socket));
  beast::flat_buffer buffer;
  for (;;) {
    boost::system::error_code ec;
    http::request_parser<http::string_body> parser;
    parser.body_limit(max_body);
    stream.expires_after(std::chrono::seconds(30));
    co_await http::async_read(stream, buffer, parser,
                              asio::redirect_error(asio::use_awaitable, ec));
    if (ec == http::error::body_limit) {
      http::response<http::string_body> too_big{http::status::payload_too_large, 11};
      too_big.set(http::field::content_type, "application/json");
      too_big.body() = R"({"error":"the body is larger than 1 MiB","key":"/"})"
                       "\n";
      too_big.keep_alive(false);
      too_big.prepare_payload();
      co_await http::async_write(stream, too_big, asio::redirect_error(asio::use_awaitable, ec));
      break;
    }
    if (ec) break;
    const auto& request = parser.get();
    const auto answer = route_control(sim_, std::string(request.method_string()),
                                      std::string(request.target()), request.body());
    http::response<http::string_body> response{static_cast<http::status>(answer.status),
                                               request.version()};
    response.set(http::field::server, "gyrorts-sim");
    response.set(http::field::content_type, "application/json");
    response.keep_alive(request.keep_alive());
    response.body() = answer.body + "\n";
    response.prepare_payload();
    co_await http::async_write(stream, response, asio::redirect_error(asio::use_awaitable, ec));
    if (ec || !response.keep_alive()) break;
  }
  boost::system::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
}

}  // namespace gyrorts::sim

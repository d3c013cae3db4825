// link.cpp: opening and closing the GeoCOM client's TCP socket or serial port.
#include "drivers/geocom/link.hpp"

#include "drivers/use_tuple.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/experimental/awaitable_operators.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/this_coro.hpp>

#include <string>

namespace gyrorts::geocom {
namespace asio = boost::asio;
using namespace asio::experimental::awaitable_operators;
using tcp = asio::ip::tcp;

namespace {

asio::awaitable<boost::system::error_code> resolve_and_connect(tcp::socket& socket,
                                                               std::string host,
                                                               std::uint16_t port) {
  tcp::resolver resolver(co_await asio::this_coro::executor);
  auto [resolve_error, endpoints] =
      co_await resolver.async_resolve(host, std::to_string(port), drivers::use_tuple);
  if (resolve_error) co_return resolve_error;
  auto [connect_error, endpoint] =
      co_await asio::async_connect(socket, endpoints, drivers::use_tuple);
  (void)endpoint;
  co_return connect_error;
}

}  // namespace

bool link_stream::is_open() const noexcept {
  return std::visit(
      [](const auto& stream) {
        if constexpr (std::is_same_v<std::decay_t<decltype(stream)>, std::monostate>) {
          return false;
        } else {
          return stream.is_open();
        }
      },
      stream_);
}

void link_stream::close() noexcept {
  boost::system::error_code ignored;
  if (auto* socket = std::get_if<tcp::socket>(&stream_); socket && socket->is_open()) {
    socket->shutdown(tcp::socket::shutdown_both, ignored);
    socket->close(ignored);
  }
  if (auto* port = std::get_if<asio::serial_port>(&stream_); port && port->is_open()) {
    port->close(ignored);
  }
}

asio::awaitable<result<void>> link_stream::open(const config& settings) {
  close();
  if (settings.kind == transport::serial) co_return open_serial(settings);

  tcp::socket socket(executor_);
  asio::steady_timer timer(executor_, settings.connect_timeout);
  // Only the error matters here, so the race may drop the loser's results.
  auto outcome = co_await (resolve_and_connect(socket, settings.host, settings.port) ||
                           timer.async_wait(drivers::use_tuple));
  if (outcome.index() == 1 || std::get<0>(outcome)) {
    co_return make_error_code(client_errc::connect_failed);
  }
  boost::system::error_code ignored;
  socket.set_option(tcp::no_delay(true), ignored);
  stream_.emplace<tcp::socket>(std::move(socket));
  co_return result<void>{};
}

result<void> link_stream::open_serial(const config& settings) {
  asio::serial_port port(executor_);
  boost::system::error_code ec;
  port.open(settings.device, ec);
  if (ec) return make_error_code(client_errc::connect_failed);
  using base = asio::serial_port_base;
  const base::parity::type parity_type = settings.parity_mode == parity::odd ? base::parity::odd
                                         : settings.parity_mode == parity::even
                                             ? base::parity::even
                                             : base::parity::none;
  port.set_option(base::baud_rate(settings.baud), ec);
  if (!ec) port.set_option(base::parity(parity_type), ec);
  if (!ec) port.set_option(base::character_size(8), ec);
  if (!ec) port.set_option(base::stop_bits(base::stop_bits::one), ec);
  if (!ec) port.set_option(base::flow_control(base::flow_control::none), ec);
  if (ec) return make_error_code(client_errc::connect_failed);
  stream_.emplace<asio::serial_port>(std::move(port));
  return {};
}

}  // namespace gyrorts::geocom

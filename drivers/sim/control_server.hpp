// control_server.hpp: the control endpoint: HTTP/1.1 on loopback (Boost.Beast, coroutines), JSON
// in and out, routed by control_routes.
#pragma once

#include "drivers/sim/simulator.hpp"

#include <boost/asio/awaitable.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <cstdint>

namespace gyrorts::sim {

class control_server {
 public:
  static constexpr std::size_t max_body = 1 << 20;

  // Binds at once (throws boost::system::system_error when it cannot).
  control_server(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& at,
                 simulator& sim);

  std::uint16_t port() const;
  void start();
  void stop();

 private:
  boost::asio::awaitable<void> accept_loop();
  boost::asio::awaitable<void> session(boost::asio::ip::tcp::socket socket);

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  simulator& sim_;
};

}  // namespace gyrorts::sim

// geocom_server.hpp: the simulator's GeoCOM TCP port: one client at a time, like a serial line
// (a new connection replaces the old one), each line answered in order after its delay.
#pragma once

#include "drivers/sim/one_client_port.hpp"
#include "drivers/sim/simulator.hpp"

#include <boost/asio/awaitable.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>

namespace gyrorts::sim {

class geocom_server {
 public:
  // The GeoCOM port of station `station` of `sim`. Binds at once (throws
  // boost::system::system_error when it cannot).
  geocom_server(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& at,
                simulator& sim, std::size_t station = 0);

  std::uint16_t port() const;
  void start();
  void stop();
  // Closes the current client's connection (it sees EOF). False when none was connected.
  bool drop();

 private:
  boost::asio::awaitable<void> session(one_client_port::socket_ptr socket,
                                       std::uint64_t generation);
  boost::asio::awaitable<void> wait_until(sim_time at);

  boost::asio::io_context& io_;
  one_client_port port_;
  simulator& sim_;
  std::size_t station_;
};

}  // namespace gyrorts::sim

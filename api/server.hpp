// server.hpp: the api's HTTP + WebSocket server (accept loop, connection limit, shutdown).
#pragma once

#include "api/backend.hpp"
#include "api/metrics.hpp"
#include "api/server_config.hpp"

#include <boost/asio/awaitable.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <chrono>
#include <memory>

namespace gyrorts::api {

struct server_state;

// Runs on the caller's io_context (any number of threads may run it); each connection has its
// own strand. `service` must outlive the server and every connection (await shutdown() first).
class server {
 public:
  server(boost::asio::io_context& io, server_config config, backend& service);
  ~server();
  server(const server&) = delete;
  server& operator=(const server&) = delete;

  // Binds, listens and starts accepting. Throws boost::system::system_error when it cannot bind.
  void start();
  // The bound address (the real port when the config asked for port 0).
  boost::asio::ip::tcp::endpoint local_endpoint() const;

  // Graceful shutdown: stop accepting; streams get a 1001 close frame; requests in hand finish;
  // after `grace` the rest is closed. Completes when every connection is gone. The caller then
  // flushes the store and lets the io_context run out.
  boost::asio::awaitable<void> shutdown(std::chrono::milliseconds grace = std::chrono::seconds(5));

  const api_counters& counters() const;

 private:
  boost::asio::awaitable<void> accept_loop();

  boost::asio::io_context& io_;
  std::shared_ptr<server_state> state_;
  boost::asio::ip::tcp::acceptor acceptor_;
};

}  // namespace gyrorts::api

// server.cpp: the accept loop, the connection registry and limit, and graceful shutdown.
#include "api/server.hpp"

#include "api/connection.hpp"
#include "api/server_state.hpp"
#include "drivers/spawn_log.hpp"
#include "drivers/use_tuple.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/experimental/awaitable_operators.hpp>
#include <boost/asio/experimental/concurrent_channel.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/this_coro.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>

#include <iostream>
#include <vector>

namespace gyrorts::api {

namespace asio = boost::asio;
using asio::ip::tcp;
using namespace asio::experimental::awaitable_operators;

void server_state::log(std::string_view line) const {
  if (config.log) {
    config.log(line);
  } else {
    std::clog << "gyrorts api: " << line << '\n';
  }
}

namespace {

// Over the connection limit: a short 503 and close, without reading the request.
asio::awaitable<void> refuse(tcp::socket socket) {
  static const std::string body =
      R"({"error":{"code":"busy","message":"too many connections, try again later"}})";
  static const std::string reply =
      "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n"
      "Connection: close\r\nRetry-After: 1\r\nContent-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;
  asio::steady_timer timer(co_await asio::this_coro::executor, std::chrono::seconds(2));
  timer.async_wait([&socket](boost::system::error_code ec) {
    if (!ec) socket.close(ec);
  });
  co_await asio::async_write(socket, asio::buffer(reply.data(), reply.size()), drivers::use_tuple);
  timer.cancel();
  boost::system::error_code ignored;
  socket.shutdown(tcp::socket::shutdown_both, ignored);
}

}  // namespace

server::server(asio::io_context& io, server_config config, backend& service)
    : io_(io),
      state_(std::make_shared<server_state>(std::move(config), service)),
      acceptor_(asio::make_strand(io)) {}

server::~server() {
  boost::system::error_code ignored;
  acceptor_.close(ignored);
}

void server::start() {
  const tcp::endpoint endpoint(asio::ip::make_address(state_->config.address), state_->config.port);
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(tcp::acceptor::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(asio::socket_base::max_listen_connections);
  state_->log("listening on " + local_endpoint().address().to_string() + ":" +
              std::to_string(local_endpoint().port()));
  asio::co_spawn(acceptor_.get_executor(), accept_loop(),
                 drivers::log_exception("gyrorts api: accept"));
}

tcp::endpoint server::local_endpoint() const {
  return acceptor_.local_endpoint();
}

const api_counters& server::counters() const {
  return state_->counters;
}

asio::awaitable<void> server::accept_loop() {
  const auto state = state_;
  for (;;) {
    auto [ec, socket] = co_await acceptor_.async_accept(asio::make_strand(io_), drivers::use_tuple);
    if (!acceptor_.is_open()) co_return;
    if (ec) {
      if (ec == asio::error::operation_aborted) co_return;
      // Out of descriptors and the like: wait a little rather than spin.
      asio::steady_timer pause(co_await asio::this_coro::executor, std::chrono::milliseconds(50));
      co_await pause.async_wait(drivers::use_tuple);
      continue;
    }
    boost::system::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    std::shared_ptr<connection> conn;
    {
      // Registered under the same lock that shutdown() sets `stopping` under: a connection is
      // either in shutdown's snapshot or never started.
      const std::lock_guard lock(state->mutex);
      if (state->stopping.load()) co_return;
      if (state->connections.size() < state->config.max_connections) {
        const std::uint64_t id = state->next_id++;
        conn = std::make_shared<connection>(state, id, std::move(socket));
        state->connections.emplace(id, conn);
      }
    }
    if (!conn) {
      state->counters.connections_refused.fetch_add(1);
      const auto ex = socket.get_executor();
      asio::co_spawn(ex, refuse(std::move(socket)), drivers::log_exception("gyrorts api: refuse"));
      continue;
    }
    state->counters.connections_open.fetch_add(1);
    asio::co_spawn(
        conn->executor(),
        [conn, state]() -> asio::awaitable<void> {
          co_await conn->run();
          state->counters.connections_open.fetch_sub(1);
        },
        drivers::log_exception("gyrorts api: connection"));
  }
}

asio::awaitable<void> server::shutdown(std::chrono::milliseconds grace) {
  const auto executor = co_await asio::this_coro::executor;
  // The last connection to end sends into this channel (thread-safe; a send before the receive
  // waits in its buffer), so shutdown sleeps until then instead of polling the registry.
  using gone_channel = asio::experimental::concurrent_channel<void(boost::system::error_code)>;
  const auto gone = std::make_shared<gone_channel>(executor, 1);
  {
    const std::lock_guard lock(state_->mutex);
    state_->stopping.store(true);
    state_->on_all_gone = [gone] {
      gone->try_send(boost::system::error_code{});
    };
  }
  asio::post(acceptor_.get_executor(), [this] {
    boost::system::error_code ignored;
    acceptor_.close(ignored);
  });
  auto snapshot = [this] {
    std::vector<std::shared_ptr<connection>> live;
    const std::lock_guard lock(state_->mutex);
    for (const auto& [id, weak] : state_->connections) {
      if (auto c = weak.lock()) live.push_back(std::move(c));
    }
    return live;
  };
  for (const auto& c : snapshot()) c->stop();

  const auto all_gone_by =
      [&](std::chrono::steady_clock::time_point deadline) -> asio::awaitable<void> {
    asio::steady_timer timer(executor, deadline);
    while (state_->live_connections() > 0 && std::chrono::steady_clock::now() < deadline) {
      co_await (gone->async_receive(drivers::use_tuple) || timer.async_wait(drivers::use_tuple));
    }
  };
  co_await all_gone_by(std::chrono::steady_clock::now() + grace);
  if (state_->live_connections() > 0) {
    state_->log("closing " + std::to_string(state_->live_connections()) +
                " connections after the grace period");
    for (const auto& c : snapshot()) c->force_close();
    co_await all_gone_by(std::chrono::steady_clock::now() + std::chrono::seconds(2));
  }
  {
    const std::lock_guard lock(state_->mutex);
    state_->on_all_gone = nullptr;
  }
  state_->log("stopped");
}

}  // namespace gyrorts::api

// geocom_server.cpp: accept loop and the serial-line-like session (framer in, replies out).
#include "drivers/sim/geocom_server.hpp"

#include "drivers/spawn_log.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/redirect_error.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>

#include <algorithm>
#include <array>

namespace gyrorts::sim {

namespace asio = boost::asio;
using asio::ip::tcp;

geocom_server::geocom_server(asio::io_context& io, const tcp::endpoint& at, simulator& sim)
    : io_(io), acceptor_(io), sim_(sim) {
  acceptor_.open(at.protocol());
  acceptor_.set_option(tcp::acceptor::reuse_address(true));
  acceptor_.bind(at);
  acceptor_.listen();
  sim_.set_dropper([this] { return drop(); });
}

std::uint16_t geocom_server::port() const {
  return acceptor_.local_endpoint().port();
}

void geocom_server::start() {
  asio::co_spawn(io_, accept_loop(), drivers::log_exception("gyrorts-sim: GeoCOM accept"));
}

void geocom_server::stop() {
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  drop();
}

bool geocom_server::drop() {
  if (!current_) return false;
  boost::system::error_code ignored;
  current_->shutdown(tcp::socket::shutdown_both, ignored);
  current_->close(ignored);
  current_.reset();
  sim_.set_connected(false);
  return true;
}

asio::awaitable<void> geocom_server::accept_loop() {
  for (;;) {
    boost::system::error_code ec;
    tcp::socket socket =
        co_await acceptor_.async_accept(asio::redirect_error(asio::use_awaitable, ec));
    if (ec) {
      if (ec == asio::error::operation_aborted || !acceptor_.is_open()) co_return;
      continue;
    }
    socket.set_option(tcp::no_delay(true), ec);
    drop();  // one client at a time: the newcomer takes the line
    current_ = std::make_shared<tcp::socket>(std::move(socket));
    sim_.set_connected(true);
    asio::co_spawn(io_, session(current_, ++generation_),
                   drivers::log_exception("gyrorts-sim: GeoCOM session"));
  }
}

asio::awaitable<void> geocom_server::wait_until(sim_time at) {
  asio::steady_timer timer(io_);
  for (;;) {
    const sim_time target = std::max(at, sim_.faults().stall_until);
    const sim_time now = sim_.now();
    if (now >= target) co_return;
    timer.expires_after(target - now);
    boost::system::error_code ec;
    co_await timer.async_wait(asio::redirect_error(asio::use_awaitable, ec));
  }
}

asio::awaitable<void> geocom_server::session(std::shared_ptr<tcp::socket> socket,
                                             std::uint64_t generation) {
  geocom::line_framer framer;
  std::array<char, 4096> buffer{};
  const auto alive = [&] {
    return socket->is_open() && generation == generation_;
  };
  for (;;) {
    boost::system::error_code ec;
    const std::size_t n = co_await socket->async_read_some(
        asio::buffer(buffer), asio::redirect_error(asio::use_awaitable, ec));
    if (ec || !alive()) break;
    framer.feed(std::string_view(buffer.data(), n));
    while (auto line = framer.next()) {
      const outgoing reply = sim_.on_line(*line);
      co_await wait_until(reply.send_at);
      if (!alive()) co_return;
      if (reply.bytes.empty()) continue;
      co_await asio::async_write(*socket, asio::buffer(reply.bytes),
                                 asio::redirect_error(asio::use_awaitable, ec));
      if (ec) break;
    }
    if (ec) break;
  }
  if (generation == generation_ && current_ == socket) {
    boost::system::error_code ignored;
    socket->close(ignored);
    current_.reset();
    sim_.set_connected(false);
  }
}

}  // namespace gyrorts::sim

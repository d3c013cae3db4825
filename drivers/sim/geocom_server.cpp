// geocom_server.cpp: accept loop and the serial-line-like session (framer in, replies out).
#include "drivers/sim/geocom_server.hpp"

#include <boost/asio/redirect_error.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>

#include <algorithm>
#include <array>

namespace gyrorts::sim {

namespace asio = boost::asio;
using asio::ip::tcp;

geocom_server::geocom_server(asio::io_context& io, const tcp::endpoint& at, simulator& sim,
                             std::size_t station)
    : io_(io), port_(io, at, "GeoCOM"), sim_(sim), station_(station) {
  sim_.set_dropper(station_, [this] { return drop(); });
}

std::uint16_t geocom_server::port() const {
  return port_.port();
}

void geocom_server::start() {
  port_.start([this](one_client_port::socket_ptr socket,
                     std::uint64_t generation) { return session(std::move(socket), generation); },
              [this] { sim_.set_connected(station_, true); });
}

void geocom_server::stop() {
  port_.stop();
  sim_.set_connected(station_, false);
}

bool geocom_server::drop() {
  if (!port_.drop()) return false;
  sim_.set_connected(station_, false);
  return true;
}

asio::awaitable<void> geocom_server::wait_until(sim_time at) {
  asio::steady_timer timer(io_);
  for (;;) {
    const sim_time target = std::max(at, sim_.faults(station_).stall_until);
    const sim_time now = sim_.now();
    if (now >= target) co_return;
    timer.expires_after(target - now);
    boost::system::error_code ec;
    co_await timer.async_wait(asio::redirect_error(asio::use_awaitable, ec));
  }
}

asio::awaitable<void> geocom_server::session(one_client_port::socket_ptr socket,
                                             std::uint64_t generation) {
  geocom::line_framer framer;
  std::array<char, 4096> buffer{};
  const auto alive = [&] {
    return port_.current(socket, generation);
  };
  for (;;) {
    boost::system::error_code ec;
    const std::size_t n = co_await socket->async_read_some(
        asio::buffer(buffer), asio::redirect_error(asio::use_awaitable, ec));
    if (ec || !alive()) break;
    framer.feed(std::string_view(buffer.data(), n));
    while (auto line = framer.next()) {
      const outgoing reply = sim_.on_line(station_, *line);
      co_await wait_until(reply.send_at);
      if (!alive()) co_return;
      if (reply.bytes.empty()) continue;
      co_await asio::async_write(*socket, asio::buffer(reply.bytes),
                                 asio::redirect_error(asio::use_awaitable, ec));
      if (ec) break;
    }
    if (ec) break;
  }
  if (port_.release(socket, generation)) sim_.set_connected(station_, false);
}

}  // namespace gyrorts::sim

// client.cpp: the GeoCOM client's coroutines: connect, reconnect with backoff, call with timeout.
#include "drivers/geocom/client.hpp"

#include "drivers/use_tuple.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/experimental/awaitable_operators.hpp>
#include <boost/asio/this_coro.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>

#include <algorithm>
#include <functional>
#include <string>
#include <tuple>
#include <variant>

namespace gyrorts::geocom {
namespace asio = boost::asio;
using namespace asio::experimental::awaitable_operators;
using tcp = asio::ip::tcp;

namespace {

using drivers::use_tuple;

asio::awaitable<boost::system::error_code> resolve_and_connect(tcp::socket& socket,
                                                               std::string host,
                                                               std::uint16_t port) {
  tcp::resolver resolver(co_await asio::this_coro::executor);
  auto [resolve_error, endpoints] =
      co_await resolver.async_resolve(host, std::to_string(port), use_tuple);
  if (resolve_error) co_return resolve_error;
  auto [connect_error, endpoint] = co_await asio::async_connect(socket, endpoints, use_tuple);
  (void)endpoint;
  co_return connect_error;
}

struct release_guard {
  std::function<void()> release;
  ~release_guard() { release(); }
};

}  // namespace

geocom_client::geocom_client(asio::any_io_executor executor, config settings)
    : strand_(asio::make_strand(std::move(executor))),
      config_(std::move(settings)),
      core_(config_.crc, config_.max_line) {}

geocom_client::~geocom_client() {
  close();
}

asio::awaitable<void> geocom_client::acquire() {
  while (busy_) {
    auto waiter =
        std::make_shared<asio::steady_timer>(strand_, asio::steady_timer::time_point::max());
    waiters_.push_back(waiter);
    co_await waiter->async_wait(use_tuple);  // woken by release() cancelling the wait
  }
  busy_ = true;
}

void geocom_client::release() noexcept {
  busy_ = false;
  for (auto& waiter : waiters_) waiter->cancel();
  waiters_.clear();
}

bool geocom_client::is_open() const noexcept {
  return (tcp_ && tcp_->is_open()) || (serial_ && serial_->is_open());
}

void geocom_client::close() noexcept {
  boost::system::error_code ignored;
  if (tcp_ && tcp_->is_open()) {
    tcp_->shutdown(tcp::socket::shutdown_both, ignored);
    tcp_->close(ignored);
  }
  if (serial_ && serial_->is_open()) serial_->close(ignored);
  core_.link_lost();
}

asio::awaitable<result<void>> geocom_client::connect() {
  co_await acquire();
  release_guard guard{[this] {
    release();
  }};
  co_return co_await do_connect();
}

asio::awaitable<result<void>> geocom_client::reconnect() {
  co_await acquire();
  release_guard guard{[this] {
    release();
  }};
  co_return co_await do_reconnect();
}

asio::awaitable<result<void>> geocom_client::do_connect() {
  close();
  if (config_.kind == transport::serial) co_return open_serial();

  auto socket = std::make_unique<tcp::socket>(strand_);
  asio::steady_timer timer(strand_, config_.connect_timeout);
  auto outcome = co_await (resolve_and_connect(*socket, config_.host, config_.port) ||
                           timer.async_wait(use_tuple));
  if (outcome.index() == 1 || std::get<0>(outcome)) {
    co_return make_error_code(client_errc::connect_failed);
  }
  boost::system::error_code ignored;
  socket->set_option(tcp::no_delay(true), ignored);
  tcp_ = std::move(socket);
  co_return result<void>{};
}

result<void> geocom_client::open_serial() {
  auto port = std::make_unique<asio::serial_port>(strand_);
  boost::system::error_code ec;
  port->open(config_.device, ec);
  if (ec) return make_error_code(client_errc::connect_failed);
  using base = asio::serial_port_base;
  const base::parity::type parity_type = config_.parity_mode == parity::odd    ? base::parity::odd
                                         : config_.parity_mode == parity::even ? base::parity::even
                                                                               : base::parity::none;
  port->set_option(base::baud_rate(config_.baud), ec);
  if (!ec) port->set_option(base::parity(parity_type), ec);
  if (!ec) port->set_option(base::character_size(8), ec);
  if (!ec) port->set_option(base::stop_bits(base::stop_bits::one), ec);
  if (!ec) port->set_option(base::flow_control(base::flow_control::none), ec);
  if (ec) return make_error_code(client_errc::connect_failed);
  serial_ = std::move(port);
  return {};
}

asio::awaitable<result<void>> geocom_client::do_reconnect() {
  auto delay = config_.reconnect_initial;
  boost::system::error_code last = make_error_code(client_errc::connect_failed);
  const int attempts = std::max(config_.reconnect_attempts, 1);
  for (int attempt = 0; attempt < attempts; ++attempt) {
    if (attempt > 0) {
      asio::steady_timer timer(strand_, delay);
      co_await timer.async_wait(use_tuple);
      delay = std::min(delay * 2, config_.reconnect_max);
    }
    auto opened = co_await do_connect();
    if (opened) co_return opened;
    last = opened.error();
  }
  co_return last;
}

asio::awaitable<void> geocom_client::read_into_buffer() {
  std::tuple<boost::system::error_code, std::size_t> outcome;
  if (tcp_ && tcp_->is_open()) {
    outcome = co_await tcp_->async_read_some(asio::buffer(buffer_), use_tuple);
  } else if (serial_ && serial_->is_open()) {
    outcome = co_await serial_->async_read_some(asio::buffer(buffer_), use_tuple);
  } else {
    outcome = {asio::error::not_connected, 0};
  }
  const auto& [ec, n] = outcome;
  if (n > 0) last_receipt_ = drivers::clock::now();
  bytes_read_ = n;
  read_error_ = ec;
}

asio::awaitable<result<void>> geocom_client::fill(std::chrono::steady_clock::time_point deadline) {
  asio::steady_timer timer(strand_, deadline);
  bytes_read_ = 0;
  read_error_ = {};
  auto outcome = co_await (read_into_buffer() || timer.async_wait(use_tuple));
  if (bytes_read_ > 0) co_return result<void>{};  // kept even if the deadline fired as well
  if (outcome.index() == 1) co_return make_error_code(client_errc::timeout);
  if (read_error_) co_return make_error_code(client_errc::link_down);
  co_return result<void>{};
}

asio::awaitable<result<void>> geocom_client::write_all(
    std::string bytes, std::chrono::steady_clock::time_point deadline) {
  asio::steady_timer timer(strand_, deadline);
  std::variant<std::tuple<boost::system::error_code, std::size_t>,
               std::tuple<boost::system::error_code>>
      outcome;
  if (tcp_ && tcp_->is_open()) {
    outcome = co_await (asio::async_write(*tcp_, asio::buffer(bytes), use_tuple) ||
                        timer.async_wait(use_tuple));
  } else if (serial_ && serial_->is_open()) {
    outcome = co_await (asio::async_write(*serial_, asio::buffer(bytes), use_tuple) ||
                        timer.async_wait(use_tuple));
  } else {
    co_return make_error_code(client_errc::not_connected);
  }
  if (outcome.index() == 1) {
    close();  // a half-written request leaves the link in an unknown state
    co_return make_error_code(client_errc::timeout);
  }
  if (std::get<0>(std::get<0>(outcome))) {
    close();
    co_return make_error_code(client_errc::link_down);
  }
  co_return result<void>{};
}

asio::awaitable<result<timed_reply>> geocom_client::call(request message,
                                                         std::chrono::milliseconds timeout) {
  co_await acquire();
  release_guard guard{[this] {
    release();
  }};
  if (!is_open()) {
    if (config_.reconnect_attempts <= 0) co_return make_error_code(client_errc::not_connected);
    auto opened = co_await do_reconnect();
    if (!opened) co_return opened.error();
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto written = co_await write_all(core_.start(std::move(message)), deadline);
  if (!written) co_return written.error();
  while (true) {
    auto filled = co_await fill(deadline);
    if (!filled) {
      if (filled.error() == client_errc::timeout) {
        core_.timed_out();  // its reply may still come: it will be discarded
      } else {
        close();
      }
      co_return filled.error();
    }
    if (auto found = core_.feed(std::string_view(buffer_.data(), bytes_read_))) {
      co_return timed_reply{std::move(*found), last_receipt_};
    }
  }
}

}  // namespace gyrorts::geocom

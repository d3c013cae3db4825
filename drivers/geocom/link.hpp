// link.hpp: the GeoCOM client's byte stream: a TCP socket or a serial port behind one interface.
#pragma once

#include "drivers/geocom/codec.hpp"
#include "drivers/geocom/config.hpp"

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/append.hpp>
#include <boost/asio/async_result.hpp>
#include <boost/asio/awaitable.hpp>
#include <boost/asio/error.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/strand.hpp>

#include <cstddef>
#include <type_traits>
#include <utility>
#include <variant>

namespace gyrorts::geocom {

// The link to the instrument as an Asio AsyncReadStream and AsyncWriteStream, whichever transport
// the configuration names, so that the client's I/O is written once for both (asio::async_write
// works on it as on a socket). Before open() or after a failed one, every operation completes
// with asio::error::not_connected; after close(), with the closed stream's own error. The
// operations forward the caller's handler to the stream itself, so per-operation cancellation
// (a deadline in a parallel group) reaches the socket or the port. Runs on one strand.
class link_stream {
 public:
  using executor_type = boost::asio::strand<boost::asio::any_io_executor>;

  explicit link_stream(executor_type executor) : executor_(std::move(executor)) {}
  link_stream(const link_stream&) = delete;
  link_stream& operator=(const link_stream&) = delete;
  ~link_stream() { close(); }

  executor_type get_executor() const noexcept { return executor_; }

  // Closes the stream there is, then opens a new one as `settings` say: TCP within
  // connect_timeout (TCP_NODELAY set), or the serial device with its baud rate and parity, 8 data
  // bits, 1 stop bit, no flow control. client_errc::connect_failed when that does not work.
  boost::asio::awaitable<result<void>> open(const config& settings);
  // Closes the stream (TCP: shut down first); operations in progress complete with an error.
  void close() noexcept;
  bool is_open() const noexcept;

  template <class MutableBufferSequence, class Token>
  auto async_read_some(const MutableBufferSequence& buffers, Token&& token) {
    return boost::asio::async_initiate<Token, void(boost::system::error_code, std::size_t)>(
        [this](auto handler, const MutableBufferSequence& b) {
          this->start(std::move(handler),
                      [&](auto& stream, auto h) { stream.async_read_some(b, std::move(h)); });
        },
        token, buffers);
  }

  template <class ConstBufferSequence, class Token>
  auto async_write_some(const ConstBufferSequence& buffers, Token&& token) {
    return boost::asio::async_initiate<Token, void(boost::system::error_code, std::size_t)>(
        [this](auto handler, const ConstBufferSequence& b) {
          this->start(std::move(handler),
                      [&](auto& stream, auto h) { stream.async_write_some(b, std::move(h)); });
        },
        token, buffers);
  }

 private:
  // Hands `handler` to `operation` on the stream there is, or completes it with not_connected.
  template <class Handler, class Operation>
  void start(Handler handler, Operation operation) {
    std::visit(
        [&](auto& stream) {
          if constexpr (std::is_same_v<std::decay_t<decltype(stream)>, std::monostate>) {
            boost::asio::post(
                executor_,
                boost::asio::append(std::move(handler),
                                    boost::system::error_code(boost::asio::error::not_connected),
                                    std::size_t{0}));
          } else {
            operation(stream, std::move(handler));
          }
        },
        stream_);
  }

  result<void> open_serial(const config& settings);

  executor_type executor_;
  std::variant<std::monostate, boost::asio::ip::tcp::socket, boost::asio::serial_port> stream_;
};

}  // namespace gyrorts::geocom

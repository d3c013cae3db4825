// batching_stream.hpp: the WebSocket stream's transport: a TCP stream that can hold what is written
// to it and send it later in one write, so that a batch of stream messages costs one system call
// instead of one per message.
#pragma once

#include "drivers/use_tuple.hpp"

#include <boost/asio/associated_executor.hpp>
#include <boost/asio/async_result.hpp>
#include <boost/asio/awaitable.hpp>
#include <boost/asio/buffer.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/role.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/teardown.hpp>
#include <boost/system/error_code.hpp>

#include <cstddef>
#include <utility>
#include <vector>

namespace gyrorts::api {

// Between hold() and the end of flush() every write is copied into a buffer and completes at once
// (through the executor, never inside the call); flush() sends the buffer with one write, and what
// is written while it is being sent goes out after it, in order. Otherwise writes go straight to
// the TCP stream. The WebSocket stream above it writes one message at a time (its pings, pongs and
// close frame included), so the bytes keep its order: nothing is written around a flush.
class batching_stream {
 public:
  using next_layer_type = boost::beast::tcp_stream;
  using executor_type = next_layer_type::executor_type;

  explicit batching_stream(next_layer_type&& next) : next_(std::move(next)) {}

  executor_type get_executor() noexcept { return next_.get_executor(); }
  next_layer_type& next_layer() noexcept { return next_; }
  const next_layer_type& next_layer() const noexcept { return next_; }

  template <class MutableBufferSequence, class ReadHandler>
  auto async_read_some(const MutableBufferSequence& buffers, ReadHandler&& handler) {
    return next_.async_read_some(buffers, std::forward<ReadHandler>(handler));
  }

  template <class ConstBufferSequence, class WriteHandler>
  auto async_write_some(const ConstBufferSequence& buffers, WriteHandler&& handler) {
    if (!holding_ && !flushing_)
      return next_.async_write_some(buffers, std::forward<WriteHandler>(handler));
    return boost::asio::async_initiate<WriteHandler, void(boost::system::error_code, std::size_t)>(
        [this](auto h, const ConstBufferSequence& b) {
          const std::size_t n = boost::asio::buffer_size(b);
          const std::size_t old = held_.size();
          held_.resize(old + n);
          boost::asio::buffer_copy(boost::asio::buffer(held_.data() + old, n), b);
          const auto ex = boost::asio::get_associated_executor(h, next_.get_executor());
          boost::asio::post(
              ex, boost::beast::bind_front_handler(std::move(h), boost::system::error_code{}, n));
        },
        handler, buffers);
  }

  // Writes are held from now until flush().
  void hold() { holding_ = true; }

  // Sends what was held in one write (and, after it, what was written meanwhile); then writes go
  // straight through again. The first error, if any.
  boost::asio::awaitable<boost::system::error_code> flush() {
    holding_ = false;
    boost::system::error_code ec;
    flushing_ = true;
    while (!held_.empty() && !ec) {
      sending_.swap(held_);
      held_.clear();
      auto [e, n] = co_await boost::asio::async_write(next_, boost::asio::buffer(sending_),
                                                      drivers::use_tuple);
      (void)n;
      ec = e;
      sending_.clear();
    }
    flushing_ = false;
    co_return ec;
  }

 private:
  next_layer_type next_;
  bool holding_ = false;
  bool flushing_ = false;
  std::vector<char> held_;     // written since hold(), not sent yet
  std::vector<char> sending_;  // being sent by flush()
};

// The WebSocket close handshake's end: that of the TCP stream underneath.
inline void teardown(boost::beast::role_type role, batching_stream& stream,
                     boost::system::error_code& ec) {
  using boost::beast::websocket::teardown;
  teardown(role, stream.next_layer(), ec);
}

template <class TeardownHandler>
void async_teardown(boost::beast::role_type role, batching_stream& stream,
                    TeardownHandler&& handler) {
  using boost::beast::websocket::async_teardown;
  async_teardown(role, stream.next_layer(), std::forward<TeardownHandler>(handler));
}

}  // namespace gyrorts::api

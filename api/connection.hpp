// connection.hpp: one client connection: HTTP requests, then possibly the WebSocket stream.
#pragma once

#include "api/batching_stream.hpp"
#include "api/routes.hpp"
#include "api/server_state.hpp"
#include "service/hub/fix_hub.hpp"

#include <boost/asio/awaitable.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/stream.hpp>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::api {

// Live stream frames written in one go at most (they share one watchdog and one write).
inline constexpr std::size_t stream_batch_max = 256;

using http_request = boost::beast::http::request<boost::beast::http::string_body>;
using http_response = boost::beast::http::response<boost::beast::http::string_body>;

// Lives on its own strand (the socket's executor); run() is its one coroutine (plus the stream's
// reader). stop() and force_close() may be called from any thread.
class connection : public std::enable_shared_from_this<connection> {
 public:
  connection(std::shared_ptr<server_state> state, std::uint64_t id,
             boost::asio::ip::tcp::socket socket);

  boost::asio::awaitable<void> run();
  boost::asio::any_io_executor executor() { return stream_.get_executor(); }
  // Graceful: finish the request in hand, then close; a stream sends a 1001 close frame.
  void stop();
  // Closes the socket now.
  void force_close();

 private:
  enum class phase : std::uint8_t { reading, handling, streaming, done };

  boost::asio::awaitable<void> serve_http();
  boost::asio::awaitable<http_response> respond(const http_request& req, bool& upgraded);
  boost::asio::awaitable<http_response> respond_api(const http_request& req,
                                                    const request_target& target, bool& upgraded);
  http_response respond_static(const http_request& req, const request_target& target);
  http_response error_response(const http_request& req, unsigned status, std::string_view code,
                               std::string_view message);
  boost::asio::awaitable<void> send_error_and_close(unsigned status, std::string_view code,
                                                    std::string_view message);

  // stream_connection.cpp
  boost::asio::awaitable<void> serve_stream(http_request req, const request_target& target,
                                            principal who);
  boost::asio::awaitable<bool> replay(std::int64_t since, const std::vector<std::string>& ids,
                                      std::map<std::string, std::int64_t>& replayed);
  boost::asio::awaitable<bool> write_frame(const std::string& text);  // under its own watchdog
  boost::asio::awaitable<bool> send_message(const std::string& text);
  // Live frames (those `replay` already sent skipped) under one watchdog, in one write.
  boost::asio::awaitable<bool> write_live(const std::vector<service::shared_frame>& batch,
                                          const std::map<std::string, std::int64_t>& replayed);
  boost::asio::awaitable<void> close_stream(const boost::beast::websocket::close_reason& reason);
  boost::asio::steady_timer watchdog(const boost::asio::any_io_executor& ex);
  boost::asio::awaitable<void> read_loop();

  std::shared_ptr<server_state> state_;
  std::uint64_t id_;
  boost::beast::tcp_stream stream_;
  std::optional<boost::beast::websocket::stream<batching_stream>> ws_;
  std::shared_ptr<service::subscription> sub_;
  service::stream_filter filter_;
  phase phase_ = phase::reading;
  bool stopping_ = false;
  bool peer_closed_ = false;
};

}  // namespace gyrorts::api

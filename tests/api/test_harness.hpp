// test_harness.hpp: the real api server on 127.0.0.1:ephemeral, and Beast HTTP/WebSocket clients.
#pragma once

#include "api/server.hpp"
#include "tests/api/memory_backend.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/fields.hpp>
#include <boost/beast/http/verb.hpp>
#include <boost/beast/websocket/stream.hpp>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace gyrorts::api::testing {

inline constexpr const char* viewer_token = "viewer-secret-7f3a";
inline constexpr const char* operator_token = "operator-secret-91bc";

// Two tokens (viewer "ana", operator "olga"), no anonymous reads, small limits for the tests.
server_config test_config();

class running_server {
 public:
  explicit running_server(server_config config = test_config(), service::hub_options hub = {});
  ~running_server();
  running_server(const running_server&) = delete;
  running_server& operator=(const running_server&) = delete;

  std::uint16_t port() const { return port_; }
  memory_backend& backend() { return *backend_; }
  server& api() { return *server_; }
  // Graceful shutdown, waited for (also done by the destructor).
  void shutdown();
  std::vector<std::string> log_lines();

 private:
  std::unique_ptr<memory_backend> backend_;
  boost::asio::io_context io_;
  std::unique_ptr<server> server_;
  std::vector<std::thread> threads_;
  std::uint16_t port_ = 0;
  bool stopped_ = false;
  std::shared_ptr<std::mutex> log_mutex_ = std::make_shared<std::mutex>();
  std::shared_ptr<std::vector<std::string>> log_ = std::make_shared<std::vector<std::string>>();
};

struct http_reply {
  unsigned status = 0;
  boost::beast::http::fields headers;
  std::string body;
  nlohmann::json json() const;     // the body parsed (fails the test when it is not JSON)
  std::string error_code() const;  // body's error.code, or ""
};

// One request on a fresh connection. `token` empty: no Authorization header.
http_reply http_call(std::uint16_t port, boost::beast::http::verb method, const std::string& target,
                     const std::string& token = "", const std::string& body = "");

// A keep-alive client for many requests (reconnects when the server closed the connection).
class http_client {
 public:
  explicit http_client(std::uint16_t port);
  http_reply call(boost::beast::http::verb method, const std::string& target,
                  const std::string& token = "", const std::string& body = "");
  // Raw bytes; returns the status of the reply (0 when the server closed without one).
  unsigned raw(const std::string& bytes);

 private:
  void connect();
  std::uint16_t port_;
  boost::asio::io_context io_;
  std::optional<boost::beast::tcp_stream> stream_;
};

// A WebSocket client driven by its own io_context with timeouts.
class ws_client {
 public:
  // Connects and upgrades; `handshake_status()` is 101 on success, else the HTTP refusal.
  ws_client(std::uint16_t port, const std::string& target, const std::string& bearer = "",
            int receive_buffer = 0);
  unsigned handshake_status() const { return status_; }
  bool open() const { return open_; }
  // The next message as JSON, or nothing on timeout or close (then close_code() says why).
  std::optional<nlohmann::json> read(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  int close_code() const { return close_code_; }
  void close();

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  unsigned status_ = 0;
  bool open_ = false;
  int close_code_ = 0;
};

}  // namespace gyrorts::api::testing

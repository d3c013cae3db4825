// http_client.hpp: a small synchronous HTTP/1.1 client (Beast) for tests on loopback.
#pragma once

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <string>

namespace gyrorts::testing {

struct http_answer {
  int status = 0;
  std::string body;
};

inline http_answer http_request(std::uint16_t port, boost::beast::http::verb method,
                                const std::string& target, const std::string& body = {},
                                const std::string& token = {}) {
  namespace http = boost::beast::http;
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket socket(io);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  http::request<http::string_body> req{method, target, 11};
  req.set(http::field::host, "127.0.0.1");
  if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
  if (!body.empty()) {
    req.set(http::field::content_type, "application/json");
    req.body() = body;
  }
  req.prepare_payload();
  http::write(socket, req);
  boost::beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(socket, buffer, res);
  boost::beast::error_code ec;
  socket.shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
  return {static_cast<int>(res.result_int()), res.body()};
}

inline http_answer http_post(std::uint16_t port, const std::string& target,
                             const std::string& body = "{}") {
  return http_request(port, boost::beast::http::verb::post, target, body);
}

inline http_answer http_get(std::uint16_t port, const std::string& target) {
  return http_request(port, boost::beast::http::verb::get, target);
}

}  // namespace gyrorts::testing

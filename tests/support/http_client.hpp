// http_client.hpp: the tests' one HTTP client: one request on a fresh loopback connection, bounded
// in time. Compiled once (http_client.cpp), so that a test file does not instantiate Beast.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <string>

namespace gyrorts::testing {

struct http_reply {
  int status = 0;  // 0: no answer (refused, cut, timed out)
  std::string body;
  nlohmann::json doc() const { return nlohmann::json::parse(body, nullptr, false); }
  // The `error.code` of a JSON error body; empty for any other body.
  std::string error_code() const {
    const auto j = doc();
    return j.is_object() && j.contains("error") && j["error"].is_object()
               ? j["error"].value("code", "")
               : "";
  }
};

// `method` is the HTTP method's name ("GET", "POST", "PUT"); `token` empty: no Authorization; a
// non-empty `body` is sent as application/json.
http_reply http_call(std::uint16_t port, const std::string& method, const std::string& target,
                     const std::string& token = {}, const std::string& body = {},
                     std::chrono::seconds timeout = std::chrono::seconds(15));

inline http_reply http_get(std::uint16_t port, const std::string& target,
                           const std::string& token = {}) {
  return http_call(port, "GET", target, token);
}
inline http_reply http_post(std::uint16_t port, const std::string& target,
                            const std::string& body = "{}", const std::string& token = {}) {
  return http_call(port, "POST", target, token, body);
}

}  // namespace gyrorts::testing

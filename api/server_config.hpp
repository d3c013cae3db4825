// server_config.hpp: what the api server needs from the configuration (the "api" keys).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::api {

enum class role : std::uint8_t { viewer, operator_ };
std::string_view to_string(role value);

struct token_config {
  std::string token;  // the bearer secret; never logged
  role access = role::viewer;
  std::string name;  // who holds it (logged and recorded with commands)
};

// Defaults are the documented ones (docs/configuration.md, section "api").
struct server_config {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8080;  // 0: an ephemeral port (tests), see server::local_endpoint()
  std::size_t max_connections = 512;
  std::size_t max_header_bytes = 16 * 1024;
  std::size_t max_body_bytes = 1024 * 1024;
  std::chrono::milliseconds request_timeout{10000};  // to receive one whole request / send a reply
  std::chrono::milliseconds idle_timeout{60000};     // keep-alive wait for the next request
  std::chrono::milliseconds handler_timeout{30000};  // for the service to answer one request
  std::chrono::milliseconds stream_write_timeout{10000};  // one WebSocket frame to a client
  std::chrono::milliseconds stream_idle_timeout{60000};   // WebSocket ping/pong liveness
  // SO_SNDBUF of a stream connection, bytes; 0: the system's (auto-tuned, up to megabytes). A
  // small buffer bounds kernel memory per client and makes a stalled client show sooner.
  std::size_t stream_send_buffer = 0;
  std::size_t stream_replay_limit = 100000;  // fixes replayed per station for `since`
  std::size_t max_track_limit = 100000;      // largest `limit` of GET /tracks
  std::size_t max_event_limit = 10000;       // largest `limit` of GET /stations/{id}/events
  std::vector<token_config> tokens;
  bool allow_anonymous_reads = false;
  std::string dashboard_dir = "api/dashboard";  // served at /; empty: no static files
  // Where the server writes its log lines (never a token); default: std::clog.
  std::function<void(std::string_view)> log;
};

}  // namespace gyrorts::api

// metrics.hpp: the api's own counters and the Prometheus text of /metrics.
#pragma once

#include "api/backend.hpp"
#include "service/hub/fix_hub.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

namespace gyrorts::api {

// Counters the server updates from any thread.
struct api_counters {
  std::array<std::atomic<std::uint64_t>, 6> responses{};  // by status class: [1]=1xx ... [5]=5xx
  std::atomic<std::uint64_t> connections_open{0};
  std::atomic<std::uint64_t> connections_refused{0};  // over the connection limit
  std::atomic<std::uint64_t> websocket_clients{0};
  std::atomic<std::uint64_t> websocket_frames_sent{0};
  std::atomic<std::uint64_t> replayed_frames{0};

  void count_response(unsigned status) {
    const unsigned cls = status / 100;
    if (cls >= 1 && cls <= 5) responses[cls].fetch_add(1, std::memory_order_relaxed);
  }
};

// Prometheus text exposition (version 0.0.4): fixes per station, fix rate, latency histogram,
// state per station, database up and queue depth, WebSocket clients and drops, HTTP responses.
std::string render_metrics(const service::hub_stats& hub, const health_view& health,
                           const api_counters& counters, const std::string& extra);

// A Prometheus label value with backslash, double quote and newline escaped.
std::string escape_label(std::string_view value);

}  // namespace gyrorts::api

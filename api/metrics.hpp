// metrics.hpp: the api's own counters and the Prometheus text of /metrics.
#pragma once

#include "api/backend.hpp"
#include "service/hub/fix_hub.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace gyrorts::api {

// Service-internal latency of a live stream message: from the instrument reply's last byte in to
// the WebSocket frame handed to the socket, per client (seconds; upper bounds of the buckets).
inline constexpr std::array<double, 20> stream_latency_buckets{
    0.00005, 0.0001, 0.00015, 0.0002, 0.0003, 0.0004, 0.0005, 0.00075, 0.001, 0.0015,
    0.002,   0.003,  0.005,   0.0075, 0.01,   0.02,   0.05,   0.1,     0.25,  1.0};

// Counters the server updates from any thread.
struct api_counters {
  std::array<std::atomic<std::uint64_t>, 6> responses{};  // by status class: [1]=1xx ... [5]=5xx
  std::atomic<std::uint64_t> connections_open{0};
  std::atomic<std::uint64_t> connections_refused{0};  // over the connection limit
  std::atomic<std::uint64_t> websocket_clients{0};
  std::atomic<std::uint64_t> websocket_frames_sent{0};
  std::atomic<std::uint64_t> replayed_frames{0};
  // stream_latency_counts[i]: frames in (bucket i-1, bucket i]; the last one: above 1 s.
  std::array<std::atomic<std::uint64_t>, stream_latency_buckets.size() + 1> stream_latency_counts{};
  std::atomic<std::uint64_t> stream_latency_sum_ns{0};

  void record_stream_latency(std::chrono::nanoseconds latency) {
    const double s = std::max(0.0, std::chrono::duration<double>(latency).count());
    std::size_t i = 0;
    while (i < stream_latency_buckets.size() && s > stream_latency_buckets[i]) ++i;
    stream_latency_counts[i].fetch_add(1, std::memory_order_relaxed);
    stream_latency_sum_ns.fetch_add(
        static_cast<std::uint64_t>(std::max<std::int64_t>(0, latency.count())),
        std::memory_order_relaxed);
  }

  void count_response(unsigned status) {
    const unsigned cls = status / 100;
    if (cls >= 1 && cls <= 5) responses[cls].fetch_add(1, std::memory_order_relaxed);
  }
};

// Prometheus text exposition (version 0.0.4): fixes per station, fix rate, latency histogram,
// state per station, database up and queue depth, WebSocket clients and drops, HTTP responses,
// and the MQTT output's figures when it has one.
std::string render_metrics(const service::hub_stats& hub, const health_view& health,
                           const api_counters& counters, const std::string& extra,
                           const std::optional<service::mqtt::mqtt_stats>& mqtt = std::nullopt);

// A Prometheus label value with backslash, double quote and newline escaped.
std::string escape_label(std::string_view value);

}  // namespace gyrorts::api

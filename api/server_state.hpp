// server_state.hpp: what every connection shares with the server (internal to api/).
#pragma once

#include "api/backend.hpp"
#include "api/metrics.hpp"
#include "api/server_config.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string_view>

namespace gyrorts::api {

class connection;

struct server_state {
  server_state(server_config c, backend& b) : config(std::move(c)), service(b) {}

  server_config config;
  backend& service;
  api_counters counters;
  std::atomic<bool> stopping{false};

  std::mutex mutex;
  std::map<std::uint64_t, std::weak_ptr<connection>> connections;
  std::uint64_t next_id = 1;
  // Set by shutdown() (under the mutex): called, under the mutex, when the last connection ends.
  std::function<void()> on_all_gone;

  // A connection's last act: it leaves the registry, and the last one wakes shutdown().
  void connection_ended(std::uint64_t id) {
    const std::lock_guard lock(mutex);
    connections.erase(id);
    if (connections.empty() && on_all_gone) on_all_gone();
  }

  void log(std::string_view line) const;
  std::size_t live_connections() {
    const std::lock_guard lock(mutex);
    return connections.size();
  }
};

}  // namespace gyrorts::api

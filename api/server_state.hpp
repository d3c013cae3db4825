// server_state.hpp: what every connection shares with the server (internal to api/).
#pragma once

#include "api/backend.hpp"
#include "api/metrics.hpp"
#include "api/server_config.hpp"

#include <atomic>
#include <cstdint>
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

  void log(std::string_view line) const;
  std::size_t live_connections() {
    const std::lock_guard lock(mutex);
    return connections.size();
  }
};

}  // namespace gyrorts::api

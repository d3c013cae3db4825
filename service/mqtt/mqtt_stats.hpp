// mqtt_stats.hpp: the MQTT publisher's figures as /metrics shows them.
#pragma once

#include <cstdint>

namespace gyrorts::service::mqtt {

struct mqtt_stats {
  bool connected = false;
  std::uint64_t published = 0;    // delivered: acknowledged by the broker (QoS 1) or written (0)
  std::uint64_t dropped = 0;      // dropped from a full outbox, or QoS 0 lost with a connection
  std::uint64_t queued = 0;       // in the outbox now
  std::uint64_t in_flight = 0;    // handed to the client, not yet delivered
  std::uint64_t connections = 0;  // connections the broker accepted, the first included
};

}  // namespace gyrorts::service::mqtt

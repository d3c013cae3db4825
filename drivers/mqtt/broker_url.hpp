// broker_url.hpp: an MQTT broker's address as the configuration gives it (mqtt:// or mqtts://).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace gyrorts::drivers::mqtt {

struct broker_url {
  std::string host;  // a name or an address (IPv6 without its brackets)
  std::uint16_t port = 1883;
  bool tls = false;
};

// Parses "mqtt://HOST[:PORT]" (port 1883 by default) or "mqtts://HOST[:PORT]" (8883); an IPv6
// address in brackets ("mqtt://[::1]:1883"). No user, path or query: those are separate keys.
// Throws std::invalid_argument saying what is wrong.
broker_url parse_broker_url(std::string_view text);

}  // namespace gyrorts::drivers::mqtt

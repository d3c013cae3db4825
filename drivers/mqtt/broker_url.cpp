// broker_url.cpp: parsing of mqtt://HOST:PORT and mqtts://HOST:PORT.
#include "drivers/mqtt/broker_url.hpp"

#include <stdexcept>

namespace gyrorts::drivers::mqtt {

broker_url parse_broker_url(std::string_view text) {
  broker_url out;
  std::string_view rest;
  if (text.rfind("mqtt://", 0) == 0) {
    rest = text.substr(7);
  } else if (text.rfind("mqtts://", 0) == 0) {
    rest = text.substr(8);
    out.tls = true;
    out.port = 8883;
  } else {
    throw std::invalid_argument("must start with mqtt:// or mqtts://");
  }
  if (rest.find_first_of("/?#") != std::string_view::npos)
    throw std::invalid_argument("must be mqtt://HOST:PORT, without a path or a query");
  if (rest.find('@') != std::string_view::npos)
    throw std::invalid_argument("must not hold a user: give /mqtt/username and /mqtt/password");
  std::string_view port_text;
  if (!rest.empty() && rest.front() == '[') {
    const auto close = rest.find(']');
    if (close == std::string_view::npos) throw std::invalid_argument("has an unclosed '['");
    out.host = std::string(rest.substr(1, close - 1));
    const auto after = rest.substr(close + 1);
    if (!after.empty()) {
      if (after.front() != ':') throw std::invalid_argument("has text after the ']'");
      port_text = after.substr(1);
      if (port_text.empty()) throw std::invalid_argument("has an empty port");
    }
  } else {
    const auto colon = rest.find(':');
    out.host = std::string(rest.substr(0, colon));
    if (colon != std::string_view::npos) {
      port_text = rest.substr(colon + 1);
      if (port_text.empty()) throw std::invalid_argument("has an empty port");
    }
  }
  if (out.host.empty()) throw std::invalid_argument("has no host");
  if (!port_text.empty()) {
    unsigned long port = 0;
    for (const char c : port_text) {
      if (c < '0' || c > '9' || port > 65535)
        throw std::invalid_argument("port must be a number 1..65535");
      port = port * 10 + static_cast<unsigned long>(c - '0');
    }
    if (port < 1 || port > 65535) throw std::invalid_argument("port must be a number 1..65535");
    out.port = static_cast<std::uint16_t>(port);
  }
  return out;
}

}  // namespace gyrorts::drivers::mqtt

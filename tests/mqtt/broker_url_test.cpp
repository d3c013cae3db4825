// broker_url_test.cpp: mqtt:// and mqtts:// URLs, their default ports, and what is refused.
#include "drivers/mqtt/broker_url.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace gyrorts::drivers::mqtt {
namespace {

TEST(BrokerUrl, PlainAndTlsWithTheirDefaultPorts) {
  auto u = parse_broker_url("mqtt://broker.mine.local");
  EXPECT_EQ(u.host, "broker.mine.local");
  EXPECT_EQ(u.port, 1883);
  EXPECT_FALSE(u.tls);
  u = parse_broker_url("mqtts://10.0.0.7");
  EXPECT_EQ(u.host, "10.0.0.7");
  EXPECT_EQ(u.port, 8883);
  EXPECT_TRUE(u.tls);
}

TEST(BrokerUrl, ExplicitPortAndBracketedIpv6) {
  auto u = parse_broker_url("mqtt://127.0.0.1:18830");
  EXPECT_EQ(u.host, "127.0.0.1");
  EXPECT_EQ(u.port, 18830);
  u = parse_broker_url("mqtts://[::1]:8884");
  EXPECT_EQ(u.host, "::1");
  EXPECT_EQ(u.port, 8884);
  EXPECT_TRUE(u.tls);
  u = parse_broker_url("mqtt://[fe80::1]");
  EXPECT_EQ(u.host, "fe80::1");
  EXPECT_EQ(u.port, 1883);
}

TEST(BrokerUrl, RefusesWhatIsNotHostAndPort) {
  for (const char* bad :
       {"", "tcp://host:1883", "http://host", "mqtt://", "mqtt://:1883",
        "mqtt://host:", "mqtt://host:0", "mqtt://host:65536", "mqtt://host:99999999999",
        "mqtt://host:12a", "mqtt://host/topic", "mqtt://host:1883?x=1", "mqtt://user:pw@host",
        "mqtt://[::1", "mqtt://[::1]x", "mqtt://[]:1883", "MQTT://host"}) {
    EXPECT_THROW(parse_broker_url(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace gyrorts::drivers::mqtt

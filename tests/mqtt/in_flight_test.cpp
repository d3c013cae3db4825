// in_flight_test.cpp: the window of undelivered messages, across a lost connection, at QoS 0 and 1.
#include "service/mqtt/in_flight.hpp"

#include <gtest/gtest.h>

namespace gyrorts::service::mqtt {
namespace {

TEST(InFlight, TheWindowFillsAndDeliveriesMakeRoom) {
  in_flight w(2, 1);
  EXPECT_TRUE(w.has_room());
  EXPECT_FALSE(w.sent(1));
  EXPECT_FALSE(w.sent(2));
  EXPECT_FALSE(w.has_room());
  EXPECT_TRUE(w.delivered(1));
  EXPECT_TRUE(w.has_room());
  EXPECT_EQ(w.size(), 1u);
}

TEST(InFlight, QosOneMessagesStayInFlightAcrossALostConnection) {
  in_flight w(8, 1);
  w.sent(10);
  w.sent(11);
  EXPECT_EQ(w.connection_lost(), 0u);
  EXPECT_EQ(w.size(), 2u);
  EXPECT_TRUE(w.delivered(10));
  EXPECT_TRUE(w.delivered(11));
  EXPECT_TRUE(w.empty());
}

TEST(InFlight, QosZeroMessagesAreLostWithTheConnection) {
  in_flight w(8, 0);
  w.sent(1);
  w.sent(2);
  EXPECT_EQ(w.connection_lost(), 2u);
  EXPECT_TRUE(w.empty());
}

TEST(InFlight, AnUnknownAcknowledgementAtQosOneIsIgnored) {
  in_flight w(8, 1);
  EXPECT_FALSE(w.delivered(42));
  EXPECT_FALSE(w.sent(42));  // not taken as delivered: it waits for its own PUBACK
  EXPECT_EQ(w.size(), 1u);
}

TEST(InFlight, AtQosZeroADeliveryBeforeSentCountsWhenSentNamesIt) {
  in_flight w(8, 0);
  EXPECT_FALSE(w.delivered(7));  // written inside the publish call, before its id came back
  EXPECT_TRUE(w.sent(7));
  EXPECT_TRUE(w.empty());
}

}  // namespace
}  // namespace gyrorts::service::mqtt

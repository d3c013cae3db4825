// outbox_test.cpp: the outbox keeps order, drops its oldest message when full and counts drops.
#include "service/mqtt/outbox.hpp"

#include <gtest/gtest.h>

namespace gyrorts::service::mqtt {
namespace {

outbox_message message(int n) {
  return {"t/" + std::to_string(n), std::make_shared<const std::string>(std::to_string(n)), false};
}

std::vector<std::string> drain(outbox& box) {
  std::vector<std::string> out;
  while (auto m = box.pop()) out.push_back(*m->payload);
  return out;
}

TEST(Outbox, KeepsOrderBelowCapacity) {
  outbox box(4);
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(box.push(message(i)));
  EXPECT_EQ(box.size(), 4u);
  EXPECT_EQ(drain(box), (std::vector<std::string>{"0", "1", "2", "3"}));
  EXPECT_EQ(box.dropped(), 0u);
  EXPECT_TRUE(box.empty());
}

TEST(Outbox, AFullOutboxDropsItsOldest) {
  outbox box(3);
  for (int i = 0; i < 7; ++i) box.push(message(i));
  EXPECT_EQ(box.size(), 3u);
  EXPECT_EQ(box.dropped(), 4u);
  EXPECT_EQ(drain(box), (std::vector<std::string>{"4", "5", "6"}));
}

TEST(Outbox, PushReportsTheDrop) {
  outbox box(1);
  EXPECT_FALSE(box.push(message(0)));
  EXPECT_TRUE(box.push(message(1)));
  EXPECT_EQ(box.dropped(), 1u);
}

TEST(Outbox, PushFrontPutsATakenMessageBackFirst) {
  outbox box(3);
  for (int i = 0; i < 3; ++i) box.push(message(i));
  auto first = box.pop();
  ASSERT_TRUE(first);
  EXPECT_FALSE(box.push_front(std::move(*first)));
  EXPECT_EQ(drain(box), (std::vector<std::string>{"0", "1", "2"}));
}

TEST(Outbox, PushFrontIntoAFullOutboxDropsTheTakenMessageAsTheOldest) {
  outbox box(2);
  box.push(message(0));
  box.push(message(1));
  auto first = box.pop();  // "0"
  box.push(message(2));    // full again
  EXPECT_TRUE(box.push_front(std::move(*first)));
  EXPECT_EQ(box.dropped(), 1u);
  EXPECT_EQ(drain(box), (std::vector<std::string>{"1", "2"}));
}

TEST(Outbox, ACapacityOfZeroHoldsOne) {
  outbox box(0);
  EXPECT_EQ(box.capacity(), 1u);
  box.push(message(0));
  box.push(message(1));
  EXPECT_EQ(drain(box), (std::vector<std::string>{"1"}));
}

}  // namespace
}  // namespace gyrorts::service::mqtt

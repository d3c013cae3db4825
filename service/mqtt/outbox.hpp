// outbox.hpp: the bounded queue of messages waiting for the broker; when full, the oldest goes.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

namespace gyrorts::service::mqtt {

struct outbox_message {
  std::string topic;
  std::shared_ptr<const std::string> payload;  // a fix's: the hub's frame text, not a copy
  bool retain = false;
};

// Not thread-safe: the publisher guards it. Pure bookkeeping, no I/O.
class outbox {
 public:
  explicit outbox(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  // Appends `m`; a full outbox first drops its oldest message. True when one was dropped.
  bool push(outbox_message m);
  // Puts back at the front a message taken by pop() that could not be handed on. A full outbox
  // (filled meanwhile) drops it instead, as the oldest. True when it was dropped.
  bool push_front(outbox_message m);
  std::optional<outbox_message> pop();

  std::size_t size() const { return queue_.size(); }
  bool empty() const { return queue_.empty(); }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::size_t capacity_;
  std::deque<outbox_message> queue_;
  std::uint64_t dropped_ = 0;
};

}  // namespace gyrorts::service::mqtt

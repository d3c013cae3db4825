// outbox.cpp: drop-oldest bookkeeping of the MQTT outbox.
#include "service/mqtt/outbox.hpp"

namespace gyrorts::service::mqtt {

bool outbox::push(outbox_message m) {
  bool dropped = false;
  if (queue_.size() >= capacity_) {
    queue_.pop_front();
    ++dropped_;
    dropped = true;
  }
  queue_.push_back(std::move(m));
  return dropped;
}

bool outbox::push_front(outbox_message m) {
  if (queue_.size() >= capacity_) {
    ++dropped_;
    return true;
  }
  queue_.push_front(std::move(m));
  return false;
}

std::optional<outbox_message> outbox::pop() {
  if (queue_.empty()) return std::nullopt;
  outbox_message m = std::move(queue_.front());
  queue_.pop_front();
  return m;
}

}  // namespace gyrorts::service::mqtt

// in_flight.hpp: the messages handed to the MQTT client and not yet delivered, within a window.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <set>

namespace gyrorts::service::mqtt {

// Pure bookkeeping, no I/O. QoS 1 messages stay in flight across a reconnect (the client resends
// them); QoS 0 ones not yet written when the connection went are lost with it. At QoS 0 the
// client may report a message written before the call that sent it has returned its id: such an
// early delivery is kept until sent() names it.
class in_flight {
 public:
  in_flight(std::size_t window, int qos) : window_(window < 1 ? 1 : window), qos_(qos) {}

  bool has_room() const { return by_mid_.size() < window_; }
  // A message handed on as `mid`; true when it was already delivered (QoS 0, early).
  bool sent(int mid);
  // The delivery of `mid` (PUBACK, or written at QoS 0); false for an id not (yet) in flight.
  bool delivered(int mid);
  // The connection went: forgets the QoS 0 messages and returns how many.
  std::size_t connection_lost();

  std::size_t size() const { return by_mid_.size(); }
  bool empty() const { return by_mid_.empty(); }
  std::size_t window() const { return window_; }

 private:
  std::size_t window_;
  int qos_;
  std::map<int, int> by_mid_;  // message id -> QoS
  std::set<int> early_;        // QoS 0: delivered before sent()
};

}  // namespace gyrorts::service::mqtt

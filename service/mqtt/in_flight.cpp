// in_flight.cpp: the in-flight window of the MQTT publisher.
#include "service/mqtt/in_flight.hpp"

namespace gyrorts::service::mqtt {

bool in_flight::sent(int mid) {
  if (early_.erase(mid) == 1) return true;
  by_mid_[mid] = qos_;
  return false;
}

bool in_flight::delivered(int mid) {
  if (by_mid_.erase(mid) == 1) return true;
  if (qos_ == 0) early_.insert(mid);
  return false;
}

std::size_t in_flight::connection_lost() {
  std::size_t lost = 0;
  for (auto it = by_mid_.begin(); it != by_mid_.end();) {
    if (it->second == 0) {
      it = by_mid_.erase(it);
      ++lost;
    } else {
      ++it;
    }
  }
  return lost;
}

}  // namespace gyrorts::service::mqtt

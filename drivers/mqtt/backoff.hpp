// backoff.hpp: the delays between reconnection attempts: doubling from a first delay to a cap.
#pragma once

#include <chrono>

namespace gyrorts::drivers::mqtt {

class backoff {
 public:
  backoff(std::chrono::milliseconds first, std::chrono::milliseconds cap)
      : first_(first), cap_(cap < first ? first : cap), next_(first) {}

  // The delay before the next attempt; the one after it is twice as long, up to the cap.
  std::chrono::milliseconds next() {
    const auto now = next_;
    next_ = next_ >= cap_ / 2 ? cap_ : next_ * 2;
    return now;
  }
  // After a connection that succeeded: start again from the first delay.
  void reset() { next_ = first_; }

 private:
  std::chrono::milliseconds first_, cap_, next_;
};

}  // namespace gyrorts::drivers::mqtt

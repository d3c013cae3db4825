// poll_grid.hpp: the tracking poll times of one station: its rate, at a phase taken from its id.
#pragma once

#include <chrono>
#include <string_view>

namespace gyrorts::service {

// The slots k * period + phase on the steady clock. Each station has its own phase (a hash of
// its id), so that the stations of one service spread their polls over the period instead of
// polling together; a poll that comes late (a stall, a slow reply) waits for the next slot of its
// own grid rather than going at once, which would line up every station the stall delayed.
class poll_grid {
 public:
  using clock = std::chrono::steady_clock;
  poll_grid(std::string_view station_id, double rate_hz);

  // The first slot strictly after `now`.
  clock::time_point next_after(clock::time_point now) const;

  clock::duration period() const { return period_; }
  clock::duration phase() const { return phase_; }  // in [0, period)

 private:
  clock::duration period_;
  clock::duration phase_;
};

}  // namespace gyrorts::service

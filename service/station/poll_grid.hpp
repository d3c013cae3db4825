// poll_grid.hpp: the tracking poll times of one station: its rate, at a phase taken from its id.
#pragma once

#include <chrono>
#include <optional>
#include <string_view>

namespace gyrorts::service {

// The slots k * period + phase on the steady clock. Each station has its own phase (a hash of
// its id), so that the stations of one service spread their polls over the period instead of
// polling together. A poll whose slot has passed by at most half a period (a slow reply, an
// instrument that holds its reply until its own next epoch) goes at once and the grid keeps its
// phase; one later than that (a stall) skips to the next slot of its own grid rather than going
// at once, which would line up every station the stall delayed.
class poll_grid {
 public:
  using clock = std::chrono::steady_clock;
  poll_grid(std::string_view station_id, double rate_hz);

  struct poll {
    clock::time_point slot;  // the grid slot this poll stands for
    clock::time_point at;    // when to send it: the slot, or now when the slot is just past
  };
  // The poll after the one of slot `previous` (none: the first poll), seen at `now`.
  poll next(std::optional<clock::time_point> previous, clock::time_point now) const;

  // The first slot strictly after `t`.
  clock::time_point next_after(clock::time_point t) const;

  clock::duration period() const { return period_; }
  clock::duration phase() const { return phase_; }  // in [0, period)

 private:
  clock::duration period_;
  clock::duration phase_;
};

}  // namespace gyrorts::service

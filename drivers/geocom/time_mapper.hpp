// time_mapper.hpp: maps instrument milliseconds to UTC from the replies' receipt times (pure).
#pragma once

#include "drivers/instrument.hpp"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace gyrorts::geocom {

// The instrument stamps measurements with its own millisecond clock (TMC_GetFullMeas: the
// distance time). For every such reply, receipt − instrument time = clock offset + delay, and
// the delay is never below its smallest value, the configured `latency` of the reply's kind (in
// tracking the distance precedes the reply by more than a single measurement's). The minimum of
// receipt − instrument time − latency over the last `window` replies therefore tracks the offset
// (and follows slow clock drift):
//   measured_at = instrument time + min(receipt − instrument time − latency).
// A reply without an instrument time gets receipt − latency. When the instrument clock jumps
// back by more than `reset_after` (a reboot), the window starts afresh.
class time_mapper {
 public:
  using clock = drivers::clock;

  explicit time_mapper(std::chrono::milliseconds latency, std::size_t window = 32,
                       std::chrono::milliseconds reset_after = std::chrono::seconds(2))
      : latency_(latency), window_(std::max<std::size_t>(window, 1)), reset_after_(reset_after) {}

  clock::time_point map(std::chrono::milliseconds instrument_time, clock::time_point received) {
    return map(instrument_time, received, latency_);
  }

  // The same for a reply whose smallest delay after its instrument time is `latency`.
  clock::time_point map(std::chrono::milliseconds instrument_time, clock::time_point received,
                        std::chrono::milliseconds latency) {
    if (last_instrument_ && instrument_time < *last_instrument_ - reset_after_) {
      reset();
      ++restarts_;
    }
    last_instrument_ = instrument_time;
    const auto instrument = std::chrono::duration_cast<clock::duration>(instrument_time);
    samples_.push_back(received.time_since_epoch() - instrument - latency);
    while (samples_.size() > window_) samples_.pop_front();
    return clock::time_point(instrument + *offset());
  }

  clock::time_point without_instrument_time(clock::time_point received) const {
    return received - latency_;
  }

  // min(receipt − instrument time − latency) over the window, if any reply was seen.
  std::optional<clock::duration> offset() const {
    if (samples_.empty()) return std::nullopt;
    return *std::min_element(samples_.begin(), samples_.end());
  }

  std::size_t samples() const noexcept { return samples_.size(); }
  // How often the instrument clock was seen to go back (the instrument restarted); reset() keeps
  // it.
  std::uint64_t restarts() const noexcept { return restarts_; }

  void reset() noexcept {
    samples_.clear();
    last_instrument_.reset();
  }

 private:
  std::chrono::milliseconds latency_;
  std::size_t window_;
  std::chrono::milliseconds reset_after_;
  std::optional<std::chrono::milliseconds> last_instrument_;
  std::deque<clock::duration> samples_;
  std::uint64_t restarts_ = 0;
};

}  // namespace gyrorts::geocom

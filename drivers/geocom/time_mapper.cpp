// time_mapper.cpp: the sliding-minimum offset between instrument time and receipt time.
#include "drivers/geocom/time_mapper.hpp"

#include <algorithm>

namespace gyrorts::geocom {

time_mapper::time_mapper(std::chrono::milliseconds latency, std::size_t window,
                         std::chrono::milliseconds reset_after)
    : latency_(latency), window_(std::max<std::size_t>(window, 1)), reset_after_(reset_after) {}

time_mapper::clock::time_point time_mapper::map(std::chrono::milliseconds instrument_time,
                                                clock::time_point received) {
  if (last_instrument_ && instrument_time < *last_instrument_ - reset_after_) reset();
  last_instrument_ = instrument_time;
  samples_.push_back(received.time_since_epoch() -
                     std::chrono::duration_cast<clock::duration>(instrument_time));
  while (samples_.size() > window_) samples_.pop_front();
  const clock::duration offset = *std::min_element(samples_.begin(), samples_.end());
  return clock::time_point(std::chrono::duration_cast<clock::duration>(instrument_time) + offset) -
         latency_;
}

time_mapper::clock::time_point time_mapper::without_instrument_time(
    clock::time_point received) const {
  return received - latency_;
}

std::optional<time_mapper::clock::duration> time_mapper::offset() const {
  if (samples_.empty()) return std::nullopt;
  return *std::min_element(samples_.begin(), samples_.end());
}

void time_mapper::reset() noexcept {
  samples_.clear();
  last_instrument_.reset();
}

}  // namespace gyrorts::geocom

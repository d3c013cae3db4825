// poll_grid.cpp: tracking poll slots, the phase from an FNV-1a hash of the station id.
#include "service/station/poll_grid.hpp"

#include <algorithm>
#include <cstdint>

namespace gyrorts::service {

namespace {

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

poll_grid::poll_grid(std::string_view station_id, double rate_hz)
    : period_(std::max<clock::duration>(
          std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / rate_hz)),
          clock::duration(1))),
      phase_(static_cast<clock::rep>(fnv1a(station_id) %
                                     static_cast<std::uint64_t>(period_.count()))) {}

poll_grid::clock::time_point poll_grid::next_after(clock::time_point now) const {
  const clock::duration since = now.time_since_epoch() - phase_;
  // Floor division (the clock may be near its epoch, so `since` can be negative).
  clock::rep k = since.count() / period_.count();
  if (since.count() % period_.count() < 0) --k;
  return clock::time_point((k + 1) * period_ + phase_);
}

poll_grid::poll poll_grid::next(std::optional<clock::time_point> previous,
                                clock::time_point now) const {
  clock::time_point slot = previous ? *previous + period_ : next_after(now - clock::duration(1));
  if (now - slot > period_ / 2) slot = next_after(now);  // too late: the next slot of the grid
  return {slot, std::max(slot, now)};
}

}  // namespace gyrorts::service

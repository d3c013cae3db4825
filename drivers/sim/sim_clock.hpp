// sim_clock.hpp: the simulator's time base (microseconds since its boot, monotonic) and ISO 8601
// UTC with microseconds.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace gyrorts::sim {

// Every simulated event is placed on this axis: microseconds since the simulator started, taken
// from the steady clock (monotonic). UTC is the boot's system time plus this.
using sim_time = std::chrono::microseconds;
using utc_time = std::chrono::time_point<std::chrono::system_clock, std::chrono::microseconds>;

inline double to_seconds(sim_time t) {
  return std::chrono::duration<double>(t).count();
}
// Rounded to the nearest microsecond.
inline sim_time from_seconds(double s) {
  return std::chrono::round<sim_time>(std::chrono::duration<double>(s));
}

class time_base {
 public:
  // Boot now.
  time_base();
  // A fixed boot instant (tests).
  explicit time_base(utc_time boot_utc);

  sim_time now() const;
  utc_time boot_utc() const { return boot_utc_; }
  utc_time to_utc(sim_time t) const { return boot_utc_ + t; }
  sim_time from_utc(utc_time t) const { return t - boot_utc_; }

 private:
  utc_time boot_utc_;
  std::chrono::steady_clock::time_point boot_steady_;
};

// "2026-03-01T08:15:02.123456Z".
std::string format_iso8601(utc_time t);
// Accepts YYYY-MM-DDTHH:MM:SS[.fraction](Z|+hh:mm|-hh:mm); a space may replace the T. Fractions
// beyond microseconds are truncated. Empty for anything else.
std::optional<utc_time> parse_iso8601(std::string_view text);

}  // namespace gyrorts::sim

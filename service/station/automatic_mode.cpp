// automatic_mode.cpp: the automatic mode's choice in each waiting state, and its backoffs.
#include "service/station/automatic_mode.hpp"

#include <algorithm>

namespace gyrorts::service {

using std::chrono::milliseconds;

std::optional<automatic_step> automatic_choice(const automatic_inputs& in) {
  using e = station_event_kind;
  switch (in.state) {
    case station_state::idle:
      // Level again, 1 s later per set-up failure in a row, at most 30 s.
      return automatic_step{e::level, milliseconds(1000 * std::clamp(in.setup_failures, 0, 30))};
    case station_state::ready_for_control_point:
      // Without the gyro, as many failures in a row as control points (or the most allowed): the
      // gyro orients instead, before any alert.
      if (in.gyro_fallback &&
          in.control_point_failures >=
              std::clamp(in.control_points, 1, std::max(in.max_control_point_failures, 1)))
        return automatic_step{e::orient, milliseconds(0)};
      if (in.control_point_failures >= in.max_control_point_failures)
        return automatic_step{e::gave_up, milliseconds(0)};
      if (in.free_station && in.every_control_point_tried && in.has_sights)
        return automatic_step{e::register_setup, milliseconds(0)};
      // 0.5 s later per control point failure in a row, at most 4 s.
      return automatic_step{e::search_control_point,
                            milliseconds(500 * std::clamp(in.control_point_failures, 0, 8))};
    case station_state::control_point_found:
    case station_state::target_found:
      return automatic_step{in.found_is_valid ? e::accept : e::refuse, milliseconds(0)};
    case station_state::set_up: {
      if (!in.has_target) return std::nullopt;
      // At once; after failures 0.5, 1, 2 ... s (250 ms doubling per failure), at most 30 s.
      const int f = std::clamp(in.target_failures, 0, 7);
      return automatic_step{e::search_target, milliseconds(f == 0 ? 0 : std::min(250 << f, 30000))};
    }
    case station_state::target_lost:
      // 1, 2, 4, 8 s ... per failure in a row (doubling), at most 10 s.
      return automatic_step{
          e::search_target,
          milliseconds(std::min(1000 << std::clamp(in.target_failures, 0, 5), 10000))};
    case station_state::alert:
      return automatic_step{e::reset, milliseconds(60000)};
    default:
      return std::nullopt;
  }
}

}  // namespace gyrorts::service

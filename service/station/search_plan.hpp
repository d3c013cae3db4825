// search_plan.hpp: where a station looks for a target, and in which order (a pure decision).
#pragma once

#include "geo/kalman.hpp"
#include "geo/polar.hpp"
#include "geo/reductions.hpp"
#include "service/config/config.hpp"

#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace gyrorts::service {

// One search: point at (hz, v), look within a square window of full width `window` (rad); with a
// distance band (m) the window is swept by PowerSearch, without one by the ATR search.
struct search_attempt {
  double hz = 0.0;
  double v = 0.0;
  double window = 0.0;
  std::string_view what;  // "prediction", "configured window", "corridor"
  std::optional<std::pair<double, double>> range;
};

// A prediction is only worth looking at while it is this recent (s): the shearer keeps its speed
// for tens of seconds, not for minutes.
inline constexpr double prediction_max_age_s = 180.0;

struct search_inputs {
  geo::station_setup setup;
  double instrument_height = 0.0;
  const target_config* target = nullptr;  // must not be null
  geo::reduction_params reduction;
  double search_window = 0.0;              // rad, full width (station "search_window_deg")
  double reacquire_window = 0.0;           // rad, full width (station "reacquire_window_deg")
  double approx_tolerance = 0.0;           // m (station "approx_tolerance")
  const geo::cv_kalman* filter = nullptr;  // the target's filter, if it has one
  double now_s = 0.0;                      // seconds since the epoch, the filter's time scale
};

// The searches in order: where the target's filter predicts it (if the filter has a recent
// state), the configured window around the target's expected position, and last the whole
// corridor as seen from the station with its distance band (docs/method.md, "Re-acquisition").
std::vector<search_attempt> plan_target_search(const search_inputs& in);

// The full width of the window around a prediction: the re-acquisition window, widened to 3 sigma
// of the predicted horizontal position either side as seen from the station, at most the search
// window (but never less than the re-acquisition window).
double prediction_window(const geo::kalman_state& predicted, const geo::grid_point& station,
                         double reacquire_window, double search_window);

}  // namespace gyrorts::service

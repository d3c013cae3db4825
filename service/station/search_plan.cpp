// search_plan.cpp: the target search plan: prediction, configured window, corridor.
#include "service/station/search_plan.hpp"

#include "geo/angles.hpp"
#include "geo/statistics.hpp"
#include "service/station/validation.hpp"

#include <algorithm>
#include <cmath>

namespace gyrorts::service {

namespace {

void step_along_corridor(const search_inputs& in, double height,
                         std::vector<search_attempt>& attempts) {
  // Points along the corridor's centre line, close enough that no window is skipped; a window
  // whenever the direction has moved by most of one. Each window is as wide as the corridor (and
  // the station's uncertainty) seen from there, at least the search window.
  const auto& r = in.target->region;
  constexpr int samples = 400;
  std::optional<search_attempt> open;
  for (int k = 0; k <= samples; ++k) {
    const double u = static_cast<double>(k) / samples;
    const geo::grid_point p{r.from_northing + u * (r.to_northing - r.from_northing),
                            r.from_easting + u * (r.to_easting - r.from_easting), height};
    const auto sight = expect_sight(in.setup.station, in.instrument_height, p,
                                    in.target->reflector_height, in.setup.omega);
    const double width =
        std::min(in.search_window + 2.0 * std::atan2(r.half_width + in.approx_tolerance,
                                                     std::max(sight.horizontal, 1.0)),
                 geo::deg_to_rad(max_atr_window_deg));
    if (open && std::abs(geo::angle_difference(sight.hz, open->hz)) < 0.45 * open->window &&
        std::abs(sight.v - open->v) < 0.45 * open->window)
      continue;
    if (open) attempts.push_back(*open);
    open = search_attempt{sight.hz, sight.v, width, "corridor (ATR windows)", std::nullopt};
  }
  if (open) attempts.push_back(*open);
}

}  // namespace

double prediction_window(const geo::kalman_state& predicted, const geo::grid_point& station,
                         double reacquire_window, double search_window) {
  const double major =
      geo::error_ellipse_of(predicted.covariance.topLeftCorner<2, 2>()).major;  // 1 sigma, m
  const double distance = std::hypot(predicted.position.northing - station.northing,
                                     predicted.position.easting - station.easting);
  if (distance <= 0.0) return std::max(reacquire_window, search_window);
  const double widened = 2.0 * std::atan2(3.0 * major, distance);
  return std::clamp(widened, reacquire_window, std::max(reacquire_window, search_window));
}

std::vector<search_attempt> plan_target_search(const search_inputs& in) {
  const target_config& target = *in.target;
  const auto& setup = in.setup;
  std::vector<search_attempt> attempts;
  if (in.filter && in.filter->initialised() &&
      in.now_s - in.filter->state().t < prediction_max_age_s) {
    const auto p =
        in.filter->predicted_direction(setup, in.now_s, target.reflector_height, in.reduction);
    const auto predicted = in.filter->state_at(in.now_s);
    const double window =
        prediction_window(predicted, setup.station, in.reacquire_window, in.search_window);
    attempts.push_back({p.hz, p.v, window, "prediction", std::nullopt});
    if (in.power_search) {
      // The ATR search stops at the prism nearest the window's centre, which may be another one
      // further along the same line of sight (a control point at the face's far end); and the
      // prism may have moved across its path (the face advanced under a station that did not).
      // So, next, a PowerSearch as wide as the corridor there, in the prediction's distance band.
      const double major = geo::error_ellipse_of(predicted.covariance.topLeftCorner<2, 2>()).major;
      const double distance = std::hypot(predicted.position.northing - setup.station.northing,
                                         predicted.position.easting - setup.station.easting);
      const double band = 3.0 * major + target.region.half_width;
      attempts.push_back(
          {p.hz, p.v, window + 2.0 * std::atan2(target.region.half_width, std::max(distance, 1.0)),
           "prediction in its distance band",
           std::pair{std::max(0.0, p.slope - band), p.slope + band}});
    }
  }
  const geo::grid_point expected_position = target_expected_position(target);
  const auto expected = expect_sight(setup.station, in.instrument_height, expected_position,
                                     target.reflector_height, setup.omega);
  attempts.push_back(
      {expected.hz, expected.v, in.search_window, "configured window", std::nullopt});
  // Last, the whole corridor as seen from the station.
  const auto& r = target.region;
  const auto a = expect_sight(setup.station, in.instrument_height,
                              {r.from_northing, r.from_easting, expected_position.height},
                              target.reflector_height, setup.omega);
  const auto b = expect_sight(setup.station, in.instrument_height,
                              {r.to_northing, r.to_easting, expected_position.height},
                              target.reflector_height, setup.omega);
  const double half_span = 0.5 * std::abs(geo::angle_difference(a.hz, b.hz));
  const double mid = geo::normalize_2pi(b.hz + 0.5 * geo::angle_difference(a.hz, b.hz));
  const double near =
      std::max(0.0, std::min(a.horizontal, b.horizontal) - r.half_width - in.approx_tolerance);
  const double far = std::max(a.horizontal, b.horizontal) + r.half_width + in.approx_tolerance;
  if (in.power_search) {
    attempts.push_back(
        {mid, expected.v, 2.0 * half_span + in.search_window, "corridor", std::pair{near, far}});
  } else {
    step_along_corridor(in, expected_position.height, attempts);
  }
  return attempts;
}

std::vector<search_attempt> plan_control_point_search(const control_point_search_inputs& in) {
  std::vector<search_attempt> attempts;
  const auto base =
      expect_sight(in.station, in.instrument_height, in.mark, in.reflector_height, 0.0);
  const double bearing = base.hz;  // the grid bearing: the direction with omega 0
  // The station's approximate position, as seen from the mark's distance.
  const double spread = 2.0 * std::atan2(in.approx_tolerance, std::max(base.horizontal, 1.0));
  const double window = in.search_window + spread;
  if (in.omega) {
    attempts.push_back({geo::normalize_2pi(bearing - *in.omega), base.v,
                        window + 2.0 * in.omega_uncertainty, "expected direction", std::nullopt});
    return attempts;
  }
  if (in.omega_prior && !in.sweep_from)
    attempts.push_back({geo::normalize_2pi(bearing - *in.omega_prior), base.v,
                        window + 2.0 * geo::deg_to_rad(prior_omega_tolerance_deg),
                        "last set-up's orientation", std::nullopt});
  const double start =
      in.sweep_from ? *in.sweep_from : geo::normalize_2pi(bearing - in.omega_prior.value_or(0.0));
  if (in.power_search) {
    const double dh =
        (in.mark.height + in.reflector_height) - (in.station.height + in.instrument_height);
    const double slope = std::hypot(base.horizontal, dh);
    const double band = in.approx_tolerance + in.distance_tolerance;
    const int sectors = 6;
    const double step = 2.0 * geo::pi / sectors;
    for (int k = 0; k < sectors; ++k)
      attempts.push_back({geo::normalize_2pi(start + k * step), base.v, step + spread,
                          "horizon sweep (PowerSearch)",
                          std::pair{std::max(0.0, slope - band), slope + band}});
    return attempts;
  }
  const double width = std::min(window, geo::deg_to_rad(max_atr_window_deg));
  const int windows = static_cast<int>(std::ceil(2.0 * geo::pi / (0.9 * width)));
  const double step = 2.0 * geo::pi / windows;
  for (int k = 0; k < windows; ++k)
    attempts.push_back({geo::normalize_2pi(start + k * step), base.v, step / 0.9,
                        "horizon sweep (ATR)", std::nullopt});
  return attempts;
}

}  // namespace gyrorts::service

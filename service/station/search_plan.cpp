// search_plan.cpp: the target search plan: prediction, configured window, corridor.
#include "service/station/search_plan.hpp"

#include "geo/angles.hpp"
#include "geo/statistics.hpp"
#include "service/station/validation.hpp"

#include <algorithm>
#include <cmath>

namespace gyrorts::service {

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
    attempts.push_back({p.hz, p.v,
                        prediction_window(in.filter->state_at(in.now_s), setup.station,
                                          in.reacquire_window, in.search_window),
                        "prediction", std::nullopt});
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
  attempts.push_back(
      {mid, expected.v, 2.0 * half_span + in.search_window, "corridor", std::pair{near, far}});
  return attempts;
}

}  // namespace gyrorts::service

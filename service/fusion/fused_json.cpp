// fused_json.cpp: JSON of a fused fix; the consistency alert's words.
#include "service/fusion/fused_json.hpp"

#include "service/hub/fix_json.hpp"

#include <cmath>
#include <cstdio>

namespace gyrorts::service::fusion {

namespace {

double sigma_of(double variance) {
  return variance > 0.0 ? std::sqrt(variance) : 0.0;
}

}  // namespace

nlohmann::json fused_to_json(const fused_fix& f, const geodetic_position& geodetic) {
  const auto& c = f.covariance;
  return {
      {"type", "target"},
      {"target", f.target},
      {"seq", f.seq},
      {"t", format_utc(f.t)},
      {"northing", f.position.x()},
      {"easting", f.position.y()},
      {"height", f.position.z()},
      {"latitude", number_or_null(geodetic.latitude)},
      {"longitude", number_or_null(geodetic.longitude)},
      {"ellipsoidal_height", number_or_null(geodetic.ellipsoidal_height)},
      {"sigma",
       {{"northing", sigma_of(c(0, 0))},
        {"easting", sigma_of(c(1, 1))},
        {"height", sigma_of(c(2, 2))},
        {"horizontal", sigma_of(c(0, 0) + c(1, 1))}}},
      {"velocity",
       {{"northing", f.velocity.x()}, {"easting", f.velocity.y()}, {"height", f.velocity.z()}}},
      {"stations", f.stations},
      {"updated_by", f.updated_by},
  };
}

std::string alert_text(const std::string& target, const alert_change& change, double threshold) {
  char figures[160];
  std::snprintf(figures, sizeof figures,
                "by %.3f m (chi-square %.1f against %.1f; %zu of the last %zu comparisons failed)",
                change.distance, change.chi2, threshold, change.failures, change.of);
  if (!change.raised)
    return "consistency: " + change.station_a + " and " + change.station_b + " agree again on " +
           target + " (" + std::to_string(change.failures) + " of the last " +
           std::to_string(change.of) + " comparisons failed)";
  return "consistency: " + change.station_a + " and " + change.station_b + " disagree on " +
         target + " " + figures +
         ": one of them has likely moved since its set-up (a support advance it did not "
         "detect); set it up again";
}

}  // namespace gyrorts::service::fusion

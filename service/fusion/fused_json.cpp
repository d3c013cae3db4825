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

target_fix target_fix_of(const fused_fix& f, const geodetic_position& geodetic) {
  target_fix t;
  t.target = f.target;
  t.seq = f.seq;
  t.t = f.t;
  t.position = {f.position.x(), f.position.y(), f.position.z()};
  t.geodetic = geodetic;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      t.covariance[static_cast<std::size_t>(3 * r + c)] = f.covariance(r, c);
  t.velocity = {f.velocity.x(), f.velocity.y(), f.velocity.z()};
  t.stations = f.stations;
  t.updated_by = f.updated_by;
  return t;
}

nlohmann::json target_fix_to_json(const target_fix& f) {
  const auto& c = f.covariance;
  return {
      {"type", "target"},
      {"target", f.target},
      {"seq", f.seq},
      {"t", format_utc(f.t)},
      {"northing", f.position.northing},
      {"easting", f.position.easting},
      {"height", f.position.height},
      {"latitude", number_or_null(f.geodetic.latitude)},
      {"longitude", number_or_null(f.geodetic.longitude)},
      {"ellipsoidal_height", number_or_null(f.geodetic.ellipsoidal_height)},
      {"sigma",
       {{"northing", sigma_of(c[0])},
        {"easting", sigma_of(c[4])},
        {"height", sigma_of(c[8])},
        {"horizontal", sigma_of(c[0] + c[4])}}},
      {"velocity",
       {{"northing", f.velocity[0]}, {"easting", f.velocity[1]}, {"height", f.velocity[2]}}},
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

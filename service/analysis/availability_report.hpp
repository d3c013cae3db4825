// availability_report.hpp: a target's availability per station and fused, as JSON and tables.
#pragma once

#include "service/analysis/availability.hpp"
#include "service/analysis/report_tables.hpp"
#include "service/station_event.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gyrorts::service {

// {"target", "from", "to", "window_s", "sigma_h_max", "max_interval_s", "stations": [source],
// "fused": source or null}; source: docs/analysis.md, "Availability". Without `from`/`to` the
// window runs from the first to the last epoch of any source; nullopt when there is none and the
// window is not given.
std::optional<nlohmann::json> availability_report(const std::string& target,
                                                  const availability_inputs& in,
                                                  std::optional<avail_time> from,
                                                  std::optional<avail_time> to,
                                                  const availability_options& options);

// The report as a table per target: one row per source, then the longest gaps.
std::string format_availability(const nlohmann::json& report, report_format format);

}  // namespace gyrorts::service

// report.hpp: one load run's figures (the JSON report) and their table.
#pragma once

#include "tools/load/histogram.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace gyrorts::load {

// {"p50", "p90", "p99", "p999", "max", "mean", "count"} in milliseconds.
nlohmann::ordered_json latency_json(const latency_histogram& h);
// {"p50", "p90", "p99", "max_bucket"} in milliseconds from Prometheus buckets (interpolated);
// "max_bucket" is the upper bound of the highest non-empty bucket.
nlohmann::ordered_json bucket_latency_json(const cumulative_buckets& b);

// The human-readable table of a report produced by gyrorts-load.
std::string report_table(const nlohmann::ordered_json& report);

}  // namespace gyrorts::load

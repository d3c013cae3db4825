// report_plots.hpp: the report's three plots from stored tracks (what `gyrorts report --svg` writes
// and GET /api/v1/plots/{kind}.svg serves).
#pragma once

#include "service/analysis/passes.hpp"
#include "service/analysis/plots.hpp"
#include "service/fix.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::service {

// One target's fixes (oldest first) and, when known, its ground truth.
struct target_track {
  std::string target;
  std::vector<fix> fixes;
  std::optional<geo::grid_point> truth;
  std::optional<line_2d> face;  // the face's direction for the passes (default: the track's TLS)
};

enum class plot_kind { errors, scatter, plan };
// "errors", "scatter", "plan"; nullopt otherwise.
std::optional<plot_kind> plot_kind_from(std::string_view name);
std::string_view to_string(plot_kind kind);

// Errors of a target: measured minus truth, or minus the mean position when no truth is given (the
// label then says "about the mean"); t in seconds since its first fix.
error_series errors_of(const target_track& track);

// errors: Fig. 14, scatter: Fig. 16, plan: the tracks with `markers` (e.g. the control point) and,
// when `passes` is given, each pass's best-fit line.
std::string render_plot(plot_kind kind, std::span<const target_track> tracks,
                        std::span<const plan_marker> markers = {},
                        const pass_options* passes = nullptr);

}  // namespace gyrorts::service

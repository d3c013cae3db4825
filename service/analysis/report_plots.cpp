// report_plots.cpp: stored tracks to the inputs of the plots (errors, truth markers, pass lines).
#include "service/analysis/report_plots.hpp"

#include <chrono>
#include <cmath>

namespace gyrorts::service {

std::optional<plot_kind> plot_kind_from(std::string_view name) {
  if (name == "errors") return plot_kind::errors;
  if (name == "scatter") return plot_kind::scatter;
  if (name == "plan") return plot_kind::plan;
  return std::nullopt;
}

std::string_view to_string(plot_kind kind) {
  switch (kind) {
    case plot_kind::errors:
      return "errors";
    case plot_kind::scatter:
      return "scatter";
    case plot_kind::plan:
      return "plan";
  }
  return "errors";
}

error_series errors_of(const target_track& track) {
  error_series s;
  s.label = track.target;
  geo::grid_point reference{};
  if (track.truth) {
    reference = *track.truth;
  } else if (!track.fixes.empty()) {
    // The mean as the first fix plus the mean difference from it (grid coordinates are large).
    const auto& p0 = track.fixes.front().position;
    double dn = 0.0, de = 0.0, dh = 0.0;
    for (const auto& f : track.fixes) {
      dn += f.position.northing - p0.northing;
      de += f.position.easting - p0.easting;
      dh += f.position.height - p0.height;
    }
    const auto n = static_cast<double>(track.fixes.size());
    reference = {p0.northing + dn / n, p0.easting + de / n, p0.height + dh / n};
    s.label += " (about the mean)";
  }
  if (track.fixes.empty()) return s;
  const auto t0 = track.fixes.front().measured_at;
  for (const auto& f : track.fixes) {
    s.t.push_back(std::chrono::duration<double>(f.measured_at - t0).count());
    s.error.push_back({f.position.northing - reference.northing,
                       f.position.easting - reference.easting,
                       f.position.height - reference.height});
  }
  return s;
}

std::string render_plot(plot_kind kind, std::span<const target_track> tracks,
                        std::span<const plan_marker> markers, const pass_options* passes) {
  bool all_truth = !tracks.empty();
  for (const auto& t : tracks) all_truth = all_truth && t.truth.has_value();
  const std::string against = all_truth ? "against the ground truth" : "about the mean";
  if (kind != plot_kind::plan) {
    std::vector<error_series> series;
    for (const auto& t : tracks) series.push_back(errors_of(t));
    if (kind == plot_kind::errors)
      return error_time_series_svg(series, "Coordinate errors per axis " + against);
    return error_scatter_svg(series, "Horizontal errors and error ellipses " + against);
  }
  std::vector<plan_track> plan;
  std::vector<plan_marker> marks(markers.begin(), markers.end());
  std::vector<plan_segment> segments;
  for (const auto& t : tracks) {
    plan_track p{t.target, {}};
    for (const auto& f : t.fixes) p.positions.push_back(f.position);
    plan.push_back(std::move(p));
    if (t.truth) marks.push_back({t.target + " truth", *t.truth});
    if (!passes) continue;
    pass_options po = *passes;
    if (t.face) po.face = t.face;
    for (const auto& pass : split_passes(t.fixes, po)) {
      // The best-fit line between the feet of the pass's ends.
      const auto foot = [&](const geo::grid_point& g) {
        const double c = chainage_on(pass.line, g);
        return geo::grid_point{pass.line.northing + c * std::cos(pass.line.azimuth),
                               pass.line.easting + c * std::sin(pass.line.azimuth), g.height};
      };
      segments.push_back({"pass " + std::to_string(pass.index), foot(pass.start_position),
                          foot(pass.end_position)});
    }
  }
  return plan_view_svg(plan, marks, segments, "Plan view of the tracks (grid)");
}

}  // namespace gyrorts::service

// availability_report.cpp: the availability report's JSON and its tables.
#include "service/analysis/availability_report.hpp"

#include "service/hub/fix_json.hpp"

#include <algorithm>
#include <cstdio>

namespace gyrorts::service {
namespace {

nlohmann::json causes_json(const std::array<double, gap_cause_count>& seconds) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 0; k < gap_cause_count; ++k)
    j[std::string(to_string(static_cast<gap_cause>(k)))] = seconds[k];
  return j;
}

nlohmann::json gap_json(const availability_gap& g) {
  return {{"start", format_utc(g.start)},
          {"end", format_utc(g.end)},
          {"duration_s", g.duration_s},
          {"cause", std::string(to_string(g.cause))},
          {"seconds", causes_json(g.seconds)}};
}

nlohmann::json source_json(const std::string& name, const availability_result& r) {
  nlohmann::json by_cause = nlohmann::json::object();
  double gap_s = 0.0;
  for (std::size_t k = 0; k < gap_cause_count; ++k) {
    by_cause[std::string(to_string(static_cast<gap_cause>(k)))] = {
        {"seconds", r.seconds_by_cause[k]}, {"gaps", r.gaps_by_cause[k]}};
    gap_s += r.seconds_by_cause[k];
  }
  nlohmann::json gaps = nlohmann::json::array();
  for (const auto& g : r.gaps) gaps.push_back(gap_json(g));
  return {{"source", name},
          {"fixes", r.fixes},
          {"qualifying", r.qualifying},
          {"available_s", r.available_s},
          {"fraction", r.fraction},
          {"gap_s", gap_s},
          {"gap_count", r.gaps.size()},
          {"longest_gap", r.longest ? gap_json(*r.longest) : nlohmann::json(nullptr)},
          {"by_cause", by_cause},
          {"gaps", gaps}};
}

std::string fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

}  // namespace

std::optional<nlohmann::json> availability_report(const std::string& target,
                                                  const availability_inputs& in,
                                                  std::optional<avail_time> from,
                                                  std::optional<avail_time> to,
                                                  const availability_options& options) {
  std::optional<avail_time> first, last;
  const auto see = [&](const std::vector<avail_epoch>& epochs) {
    if (epochs.empty()) return;
    if (!first || epochs.front().t < *first) first = epochs.front().t;
    if (!last || epochs.back().t > *last) last = epochs.back().t;
  };
  for (const auto& s : in.stations) see(s.epochs);
  see(in.fused);
  if (!first && !(from && to)) return std::nullopt;
  const avail_time a = from ? *from : *first, b = to ? *to : *last;

  nlohmann::json stations = nlohmann::json::array();
  std::vector<std::vector<cause_interval>> causes;
  for (const auto& s : in.stations) {
    causes.push_back(station_cause_intervals(s.events, a, b));
    stations.push_back(
        source_json(s.station, compute_availability(s.epochs, causes.back(), a, b, options)));
  }
  nlohmann::json fused(nullptr);
  if (!in.fused.empty()) {
    const auto fused_causes = fused_cause_intervals(causes, a, b);
    fused = source_json("fused", compute_availability(in.fused, fused_causes, a, b, options));
  }
  return nlohmann::json{
      {"target", target},
      {"from", format_utc(a)},
      {"to", format_utc(b)},
      {"window_s", std::chrono::duration<double>(b - a).count()},
      {"sigma_h_max", options.sigma_h_max},
      {"max_interval_s", std::chrono::duration<double>(options.max_interval).count()},
      {"stations", stations},
      {"fused", fused}};
}

std::string format_availability(const nlohmann::json& report, report_format format) {
  std::vector<std::vector<std::string>> t{
      {"Source", "Fixes", "Qualifying", "Available (%)", "Gap time (s)", "Gaps", "Longest gap (s)",
       "Its cause", "Occlusion (s)", "Re-set-up (s)", "Link (s)", "Precision (s)", "Other (s)"}};
  std::vector<nlohmann::json> sources(report["stations"].begin(), report["stations"].end());
  if (!report["fused"].is_null()) sources.push_back(report["fused"]);
  struct listed {
    std::string source;
    nlohmann::json gap;
  };
  std::vector<listed> gaps;
  for (const auto& s : sources) {
    const auto& longest = s["longest_gap"];
    const auto& c = s["by_cause"];
    t.push_back({s["source"].get<std::string>(), std::to_string(s["fixes"].get<std::size_t>()),
                 std::to_string(s["qualifying"].get<std::size_t>()),
                 fixed(100.0 * s["fraction"].get<double>(), 2), fixed(s["gap_s"].get<double>(), 1),
                 std::to_string(s["gap_count"].get<std::size_t>()),
                 longest.is_null() ? "-" : fixed(longest["duration_s"].get<double>(), 1),
                 longest.is_null() ? "-" : longest["cause"].get<std::string>(),
                 fixed(c["occlusion"]["seconds"].get<double>(), 1),
                 fixed(c["resetup"]["seconds"].get<double>(), 1),
                 fixed(c["link"]["seconds"].get<double>(), 1),
                 fixed(c["precision"]["seconds"].get<double>(), 1),
                 fixed(c["other"]["seconds"].get<double>(), 1)});
    for (const auto& g : s["gaps"]) gaps.push_back({s["source"].get<std::string>(), g});
  }
  std::stable_sort(gaps.begin(), gaps.end(), [](const listed& x, const listed& y) {
    return x.gap["duration_s"].get<double>() > y.gap["duration_s"].get<double>();
  });
  const bool md = format == report_format::markdown;
  std::string out =
      (md ? "### " : "") + std::string("Availability of ") + report["target"].get<std::string>() +
      ": " + report["from"].get<std::string>() + " to " + report["to"].get<std::string>() + " (" +
      fixed(report["window_s"].get<double>(), 1) +
      " s), sigma_h <= " + fixed(report["sigma_h_max"].get<double>(), 3) + " m, fixes at most " +
      fixed(report["max_interval_s"].get<double>(), 2) + " s apart\n\n";
  out += render_table(t, format);
  if (!gaps.empty()) {
    std::vector<std::vector<std::string>> g{{"Source", "Start", "End", "Duration (s)", "Cause"}};
    for (std::size_t k = 0; k < std::min<std::size_t>(gaps.size(), 10); ++k)
      g.push_back({gaps[k].source, gaps[k].gap["start"].get<std::string>(),
                   gaps[k].gap["end"].get<std::string>(),
                   fixed(gaps[k].gap["duration_s"].get<double>(), 1),
                   gaps[k].gap["cause"].get<std::string>()});
    out += std::string("\n") + (md ? "### " : "") + "Longest gaps\n\n" + render_table(g, format);
  }
  return out;
}

}  // namespace gyrorts::service

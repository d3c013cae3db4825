// availability.cpp: gaps between qualifying fixes, split over the causes the station states give.
#include "service/analysis/availability.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace gyrorts::service {
namespace {

double seconds_of(avail_time::duration d) {
  return std::chrono::duration<double>(d).count();
}

// The gap (a, b) with its time split over `causes`; `coarse`: the epochs of the usable fixes in the
// window whose sigma_h was above the threshold, sorted.
availability_gap split_gap(avail_time a, avail_time b, std::span<const cause_interval> causes,
                           std::span<const avail_time> coarse) {
  struct piece {
    avail_time lo, hi;
    std::optional<gap_cause> cause;
    bool from_event = false;  // covered by a cause interval (not by coarse fixes)
  };
  std::vector<piece> pieces;
  avail_time at = a;
  for (const auto& c : causes) {
    if (c.end <= a || c.start >= b) continue;
    const auto lo = std::max(a, c.start), hi = std::min(b, c.end);
    if (lo >= hi) continue;
    if (lo > at) pieces.push_back({at, lo, std::nullopt});
    pieces.push_back({lo, hi, c.cause, true});
    at = std::max(at, hi);
  }
  if (at < b) pieces.push_back({at, b, std::nullopt});
  // An uncovered piece with coarse fixes in it: precision from its first such fix to its last
  // (or to the piece's end where the gap ends there, from its start where the gap starts there).
  std::vector<piece> split;
  for (const auto& p : pieces) {
    if (p.cause) {
      split.push_back(p);
      continue;
    }
    const auto lo = std::lower_bound(coarse.begin(), coarse.end(), p.lo);
    const auto hi = std::lower_bound(coarse.begin(), coarse.end(), p.hi);
    if (lo == hi) {
      split.push_back(p);
      continue;
    }
    const avail_time first = p.lo == a ? a : *lo;
    const avail_time last = p.hi == b ? b : *(hi - 1);
    if (first > p.lo) split.push_back({p.lo, first, std::nullopt});
    if (last > first) split.push_back({first, last, gap_cause::precision});
    if (p.hi > last) split.push_back({last, p.hi, std::nullopt});
  }
  pieces = std::move(split);
  // Uncovered time before the first piece a cause interval covers takes its cause, later
  // uncovered time the cause of the one before it.
  std::optional<gap_cause> first;
  for (const auto& p : pieces)
    if (p.from_event) {
      first = p.cause;
      break;
    }
  std::optional<gap_cause> last = first;
  availability_gap g;
  g.start = a;
  g.end = b;
  g.duration_s = seconds_of(b - a);
  for (const auto& p : pieces) {
    if (p.from_event) last = p.cause;
    const auto cause = p.cause ? *p.cause : last.value_or(gap_cause::other);
    g.seconds[static_cast<std::size_t>(cause)] += seconds_of(p.hi - p.lo);
  }
  std::size_t best = 0;
  for (std::size_t k = 1; k < gap_cause_count; ++k)
    if (g.seconds[k] > g.seconds[best]) best = k;
  g.cause = static_cast<gap_cause>(best);
  return g;
}

// The first word of an event's reason: the event that caused the change ("lost: ..." -> "lost").
std::string_view reason_event(std::string_view reason) {
  const auto end = reason.find_first_of(": (");
  return reason.substr(0, end == std::string_view::npos ? reason.size() : end);
}

std::optional<gap_cause> cause_of_state(std::string_view state) {
  if (state == "tracking") return std::nullopt;
  if (state == "disconnected") return gap_cause::link;
  if (state == "searching_target" || state == "target_found" || state == "target_lost")
    return gap_cause::occlusion;
  if (state == "alert" || state.empty()) return gap_cause::other;
  // idle (connected, or reset), levelling, orienting, control points, set_up, calibrating_gyro.
  return gap_cause::resetup;
}

// Appends [lo, hi) with `cause` clipped to [from, to], merged with an equal neighbour.
void append(std::vector<cause_interval>& out, avail_time lo, avail_time hi,
            std::optional<gap_cause> cause, avail_time from, avail_time to) {
  lo = std::max(lo, from);
  hi = std::min(hi, to);
  if (!cause || lo >= hi) return;
  if (!out.empty() && out.back().cause == *cause && out.back().end == lo) {
    out.back().end = hi;
    return;
  }
  out.push_back({lo, hi, *cause});
}

// Resetup outranks link, link occlusion, occlusion other (fused gaps).
int strength(gap_cause c) {
  switch (c) {
    case gap_cause::resetup:
      return 3;
    case gap_cause::link:
      return 2;
    case gap_cause::occlusion:
      return 1;
    case gap_cause::precision:
    case gap_cause::other:
      return 0;
  }
  return 0;
}

std::optional<gap_cause> cause_at(const std::vector<cause_interval>& intervals, avail_time t) {
  for (const auto& c : intervals)
    if (c.start <= t && t < c.end) return c.cause;
  return std::nullopt;
}

}  // namespace

std::string_view to_string(gap_cause cause) {
  static constexpr std::array<std::string_view, gap_cause_count> names{
      "occlusion", "resetup", "link", "precision", "other"};
  return names.at(static_cast<std::size_t>(cause));
}

availability_result compute_availability(std::span<const avail_epoch> epochs,
                                         std::span<const cause_interval> causes, avail_time from,
                                         avail_time to, const availability_options& options) {
  availability_result r;
  if (to < from) to = from;
  r.window_s = seconds_of(to - from);
  std::vector<avail_time> coarse;
  for (const auto& e : epochs)
    if (e.t >= from && e.t <= to && e.usable && !(e.sigma_h <= options.sigma_h_max))
      coarse.push_back(e.t);
  const auto add_gap = [&](avail_time a, avail_time b) {
    r.gaps.push_back(split_gap(a, b, causes, coarse));
  };
  avail_time previous = from;
  for (const auto& e : epochs) {
    if (e.t < from || e.t > to) continue;
    ++r.fixes;
    if (!e.usable || !(e.sigma_h <= options.sigma_h_max)) continue;
    ++r.qualifying;
    if (e.t - previous > options.max_interval) add_gap(previous, e.t);
    previous = e.t;
  }
  if (to - previous > options.max_interval) add_gap(previous, to);
  double missing = 0.0;
  for (const auto& g : r.gaps) {
    missing += g.duration_s;
    for (std::size_t k = 0; k < gap_cause_count; ++k) r.seconds_by_cause[k] += g.seconds[k];
    ++r.gaps_by_cause[static_cast<std::size_t>(g.cause)];
    if (!r.longest || g.duration_s > r.longest->duration_s) r.longest = g;
  }
  r.available_s = std::max(0.0, r.window_s - missing);
  r.fraction = r.window_s > 0.0 ? r.available_s / r.window_s : 1.0;
  return r;
}

std::vector<cause_interval> station_cause_intervals(std::span<const station_event> events,
                                                    avail_time from, avail_time to) {
  std::vector<cause_interval> out;
  std::optional<gap_cause> current;
  std::optional<avail_time> since;
  for (const auto& e : events) {
    if (e.type != station_event::kind::state_change) continue;
    const auto why = reason_event(e.reason);
    std::optional<gap_cause> next;
    if (e.state == "tracking")
      next = std::nullopt;
    else if (why == "link_lost" || e.state == "disconnected")
      next = gap_cause::link;
    else if (why == "moved")
      next = gap_cause::resetup;
    else if (why == "lost")
      next = gap_cause::occlusion;
    else if (current)
      next = current;
    else
      next = cause_of_state(e.state);
    if (since) append(out, *since, e.t, current, from, to);
    current = next;
    since = e.t;
  }
  if (since) append(out, *since, to, current, from, to);
  return out;
}

std::vector<cause_interval> fused_cause_intervals(
    std::span<const std::vector<cause_interval>> stations, avail_time from, avail_time to) {
  std::vector<cause_interval> out;
  if (stations.empty()) return out;
  std::vector<avail_time> bounds{from, to};
  for (const auto& s : stations)
    for (const auto& c : s) {
      bounds.push_back(std::clamp(c.start, from, to));
      bounds.push_back(std::clamp(c.end, from, to));
    }
  std::sort(bounds.begin(), bounds.end());
  bounds.erase(std::unique(bounds.begin(), bounds.end()), bounds.end());
  for (std::size_t k = 0; k + 1 < bounds.size(); ++k) {
    std::optional<gap_cause> all;
    for (const auto& s : stations) {
      const auto c = cause_at(s, bounds[k]);
      if (!c) {
        all.reset();
        break;
      }
      if (!all || strength(*c) > strength(*all)) all = c;
    }
    append(out, bounds[k], bounds[k + 1], all, from, to);
  }
  return out;
}

}  // namespace gyrorts::service

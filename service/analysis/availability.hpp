// availability.hpp: how much of the time a qualifying fix was there, its gaps and their causes.
#pragma once

#include "service/station_event.hpp"

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::service {

// Why a source had no qualifying fix (docs/analysis.md, "Availability").
// precision: the station tracked, but its fixes' sigma_h was above the threshold (a long sight, a
// weak set-up); other: nothing recorded says why.
enum class gap_cause : std::uint8_t { occlusion, resetup, link, precision, other };
inline constexpr std::size_t gap_cause_count = 5;
std::string_view to_string(gap_cause cause);

using avail_time = std::chrono::system_clock::time_point;

// One fix epoch of a source (a station's fixes, or the fused track) with its horizontal sigma, m:
// the semi-major axis of its standard error ellipse (the largest standard deviation in any
// horizontal direction); `usable` false for a fix that does not count whatever its
// sigma (predicted, rejected by the filter, measured on a stale set-up).
struct avail_epoch {
  avail_time t;
  double sigma_h = 0.0;
  bool usable = true;
};

// The cause of [start, end): sorted by start, not overlapping.
struct cause_interval {
  avail_time start, end;
  gap_cause cause = gap_cause::other;
};

struct availability_options {
  double sigma_h_max = 0.01;  // m: a fix qualifies with sigma_h <= this
  // Consecutive qualifying fixes further apart than this leave a gap.
  std::chrono::microseconds max_interval{500000};
};

// A gap: from the qualifying fix (or the window's start) before it to the one (or the window's
// end) after it; `seconds` per cause sum to duration_s; `cause` the one with the largest share.
struct availability_gap {
  avail_time start, end;
  double duration_s = 0.0;
  gap_cause cause = gap_cause::other;
  std::array<double, gap_cause_count> seconds{};
};

struct availability_result {
  double window_s = 0.0;     // to - from
  double available_s = 0.0;  // window_s minus the gaps
  double fraction = 0.0;     // available_s / window_s (1 for an empty window)
  std::size_t fixes = 0;     // epochs in the window
  std::size_t qualifying = 0;
  std::vector<availability_gap> gaps;                        // in time order
  std::optional<availability_gap> longest;                   // the first of the longest
  std::array<double, gap_cause_count> seconds_by_cause{};    // all gaps' time per cause
  std::array<std::size_t, gap_cause_count> gaps_by_cause{};  // gaps per (largest-share) cause
};

// `epochs` sorted by t; those outside [from, to] are ignored. A gap is the span between two
// consecutive qualifying epochs (the window's ends included as bounds) longer than max_interval;
// all of it is unavailable. Its time is split over `causes`: time no interval covers is
// `precision` when a usable fix too coarse for the threshold fell in it (between its first such
// fix and its last, the gap's ends included when it has one), else it takes the cause of the
// covered piece after it within the gap (before the first covered piece), else of the one before
// it, else `other`.
availability_result compute_availability(std::span<const avail_epoch> epochs,
                                         std::span<const cause_interval> causes, avail_time from,
                                         avail_time to, const availability_options& options);

// A station's cause intervals over [from, to] from its state changes (sorted by t; other kinds
// are skipped; the last change before `from` gives the state at `from`). Tracking has no cause.
// A change's reason names the event that caused it ("lost: ...", "moved (operator)"): `lost`
// starts an occlusion, `moved` a re-set-up, `link_lost` (or entering disconnected) a link outage;
// any other change keeps the cause of the outage it is part of; leaving tracking otherwise, or a
// first state, takes the cause of the state (searching_target,
// target_found, target_lost: occlusion; disconnected: link; alert: other; idle and the set-up
// states: resetup).
std::vector<cause_interval> station_cause_intervals(std::span<const station_event> events,
                                                    avail_time from, avail_time to);

// The fused track's cause intervals: where every station has a cause, the strongest of theirs
// (resetup, then link, then occlusion, then other); where one of them tracks, none.
std::vector<cause_interval> fused_cause_intervals(
    std::span<const std::vector<cause_interval>> stations, avail_time from, avail_time to);

// What the store reads for one target (store::query_client::availability_inputs).
struct availability_inputs {
  struct station_rows {
    std::string station;
    std::vector<avail_epoch> epochs;    // its fixes of the target, oldest first
    std::vector<station_event> events;  // its state changes, oldest first
  };
  std::vector<station_rows> stations;  // every station with a fix of the target, by id
  std::vector<avail_epoch> fused;      // the fused track (target_track), oldest first
};

}  // namespace gyrorts::service

// availability_test.cpp: gaps, fractions and causes of availability against figures worked by hand.
#include "service/analysis/availability.hpp"
#include "service/analysis/availability_report.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace gyrorts::testing {
namespace {

using service::avail_epoch;
using service::avail_time;
using service::cause_interval;
using service::gap_cause;

const avail_time t0 = avail_time{} + std::chrono::seconds(1'800'000'000);

// t0 + s seconds (s a multiple of 1 us).
avail_time at(double s) {
  return t0 + std::chrono::microseconds(static_cast<std::int64_t>(s * 1e6 + (s >= 0 ? 0.5 : -0.5)));
}

std::size_t idx(gap_cause c) {
  return static_cast<std::size_t>(c);
}

service::station_event change(double s, std::string from, std::string to, std::string reason) {
  service::station_event e;
  e.type = service::station_event::kind::state_change;
  e.station = "st";
  e.t = at(s);
  e.from_state = std::move(from);
  e.state = std::move(to);
  e.reason = std::move(reason);
  return e;
}

// A fix every 0.25 s over [0, 10] s, none strictly between 2 and 5 s; the one at 7.0 s has
// sigma_h 2 cm, the one at 8.0 s is not usable, the one at 8.25 s has 1.1 cm.
std::vector<avail_epoch> ten_seconds() {
  std::vector<avail_epoch> e;
  for (int k = 0; k <= 40; ++k) {
    const double s = 0.25 * k;
    if (s > 2.0 && s < 5.0) continue;
    avail_epoch x{at(s), 0.003, true};
    if (s == 7.0) x.sigma_h = 0.02;
    if (s == 8.0) x.usable = false;
    if (s == 8.25) x.sigma_h = 0.011;
    e.push_back(x);
  }
  return e;
}

// By hand: 41 epochs less the 11 at 2.25..4.75 s = 30; 3 do not qualify, 27 do. Spacings of the
// qualifying ones: 2.0 -> 5.0 (3 s, a gap), 6.75 -> 7.25 (0.5 s: not more than 0.5, no gap),
// 7.75 -> 8.5 (0.75 s, a gap). Gaps 3.75 s of 10: 62.5 %.
TEST(Availability, GapsAndFraction) {
  const auto epochs = ten_seconds();
  // Occlusion over [2.5, 4), re-set-up over [4, 4.5); the rest of the first gap is uncovered.
  const std::vector<cause_interval> causes{{at(2.5), at(4.0), gap_cause::occlusion},
                                           {at(4.0), at(4.5), gap_cause::resetup}};
  const auto r = service::compute_availability(epochs, causes, at(0), at(10), {});
  EXPECT_EQ(r.fixes, 30u);
  EXPECT_EQ(r.qualifying, 27u);
  EXPECT_DOUBLE_EQ(r.window_s, 10.0);
  ASSERT_EQ(r.gaps.size(), 2u);
  EXPECT_EQ(r.gaps[0].start, at(2.0));
  EXPECT_EQ(r.gaps[0].end, at(5.0));
  EXPECT_DOUBLE_EQ(r.gaps[0].duration_s, 3.0);
  // [2, 2.5) uncovered before the first covered piece: occlusion; [4.5, 5) after resetup: resetup.
  EXPECT_DOUBLE_EQ(r.gaps[0].seconds[idx(gap_cause::occlusion)], 2.0);
  EXPECT_DOUBLE_EQ(r.gaps[0].seconds[idx(gap_cause::resetup)], 1.0);
  EXPECT_EQ(r.gaps[0].cause, gap_cause::occlusion);
  EXPECT_EQ(r.gaps[1].start, at(7.75));
  EXPECT_EQ(r.gaps[1].end, at(8.5));
  EXPECT_DOUBLE_EQ(r.gaps[1].duration_s, 0.75);
  // No interval touches it; the 8.25 s fix in it was usable but too coarse: precision.
  EXPECT_EQ(r.gaps[1].cause, gap_cause::precision);
  EXPECT_DOUBLE_EQ(r.gaps[1].seconds[idx(gap_cause::precision)], 0.75);
  EXPECT_DOUBLE_EQ(r.available_s, 6.25);
  EXPECT_DOUBLE_EQ(r.fraction, 0.625);
  EXPECT_DOUBLE_EQ(r.seconds_by_cause[idx(gap_cause::occlusion)], 2.0);
  EXPECT_DOUBLE_EQ(r.seconds_by_cause[idx(gap_cause::resetup)], 1.0);
  EXPECT_DOUBLE_EQ(r.seconds_by_cause[idx(gap_cause::link)], 0.0);
  EXPECT_DOUBLE_EQ(r.seconds_by_cause[idx(gap_cause::precision)], 0.75);
  EXPECT_DOUBLE_EQ(r.seconds_by_cause[idx(gap_cause::other)], 0.0);
  EXPECT_EQ(r.gaps_by_cause[idx(gap_cause::occlusion)], 1u);
  EXPECT_EQ(r.gaps_by_cause[idx(gap_cause::precision)], 1u);
  EXPECT_EQ(r.gaps_by_cause[idx(gap_cause::other)], 0u);
  EXPECT_EQ(r.gaps_by_cause[idx(gap_cause::resetup)], 0u);
  ASSERT_TRUE(r.longest);
  EXPECT_EQ(r.longest->start, at(2.0));
}

// A looser threshold and a longer interval: with sigma_h <= 0.015 m the 8.25 s fix counts (7.75 ->
// 8.25: 0.5 s, no gap); with 1 s allowed only the 3 s gap stays: 70 %.
TEST(Availability, OptionsMoveTheGaps) {
  const auto epochs = ten_seconds();
  service::availability_options o;
  o.sigma_h_max = 0.015;
  auto r = service::compute_availability(epochs, {}, at(0), at(10), o);
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(r.fraction, 0.7);
  o.sigma_h_max = 0.01;
  o.max_interval = std::chrono::seconds(1);
  r = service::compute_availability(epochs, {}, at(0), at(10), o);
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(r.fraction, 0.7);
  EXPECT_EQ(r.gaps[0].cause, gap_cause::other);
}

// A gap (0, 6) of qualifying fixes: fixes too coarse at 1, 1.5 and 2 s, the station lost the
// target at 3 s and tracked again at 5 s. [0, 2): precision (from the gap's start to its last
// coarse fix), [2, 3): uncovered, before the occlusion: occlusion; [3, 5) occlusion; [5, 6) after
// it.
TEST(Availability, PrecisionBeforeAnOcclusion) {
  const std::vector<avail_epoch> e{{at(0), 0.004, true},    {at(1), 0.02, true},
                                   {at(1.5), 0.02, true},   {at(2), 0.02, true},
                                   {at(2.5), 0.001, false}, {at(6), 0.004, true}};
  const std::vector<cause_interval> causes{{at(3), at(5), gap_cause::occlusion}};
  const auto r = service::compute_availability(e, causes, at(0), at(6), {});
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(r.gaps[0].seconds[idx(gap_cause::precision)], 2.0);
  EXPECT_DOUBLE_EQ(r.gaps[0].seconds[idx(gap_cause::occlusion)], 4.0);
  EXPECT_EQ(r.gaps[0].cause, gap_cause::occlusion);
  EXPECT_DOUBLE_EQ(r.fraction, 0.0);
}

// Fixes every 0.5 s over [1, 9] in a window [0, 10] (and two outside it): 1 s missing at each end,
// 80 %. No fix at all: the whole window is one gap.
TEST(Availability, WindowEnds) {
  std::vector<avail_epoch> e{{at(-1), 0.001, true}};
  for (int k = 0; k <= 16; ++k) e.push_back({at(1.0 + 0.5 * k), 0.001, true});
  e.push_back({at(11), 0.001, true});
  const std::vector<cause_interval> causes{{at(-5), at(0.5), gap_cause::link}};
  const auto r = service::compute_availability(e, causes, at(0), at(10), {});
  EXPECT_EQ(r.fixes, 17u);
  ASSERT_EQ(r.gaps.size(), 2u);
  EXPECT_DOUBLE_EQ(r.fraction, 0.8);
  // [0, 0.5) link, [0.5, 1) after it: link too.
  EXPECT_EQ(r.gaps[0].cause, gap_cause::link);
  EXPECT_DOUBLE_EQ(r.gaps[0].seconds[idx(gap_cause::link)], 1.0);
  EXPECT_EQ(r.gaps[1].cause, gap_cause::other);

  const auto none = service::compute_availability({}, {}, at(0), at(10), {});
  ASSERT_EQ(none.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(none.gaps[0].duration_s, 10.0);
  EXPECT_DOUBLE_EQ(none.fraction, 0.0);
}

// A station loses the target at 2 s (occlusion), its support is moved at 4 s (re-set-up), its link
// drops at 7 s and it tracks again at 9 s; a command event between is not a state change.
TEST(Availability, CausesFromStateChanges) {
  std::vector<service::station_event> events{
      change(-5, "target_found", "tracking", "accept (auto)"),
      change(2, "tracking", "searching_target", "lost: tracking shearer"),
      change(3, "searching_target", "set_up", "not_found: no prism"),
      change(3.5, "set_up", "searching_target", "search_target (auto)"),
      change(4, "searching_target", "levelling", "moved (auto)"),
      change(6, "levelling", "orienting", "levelled: 12\""),
      change(7, "orienting", "disconnected", "link_lost: timeout"),
      change(8, "disconnected", "idle", "connected: TS60"),
      change(8.5, "idle", "levelling", "level (auto)"),
      change(9, "target_found", "tracking", "accept (auto)"),
  };
  auto command = change(5, "levelling", "orienting", "moved");
  command.type = service::station_event::kind::command;
  events.insert(events.begin() + 5, command);
  const auto c = service::station_cause_intervals(events, at(0), at(10));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].start, at(2));
  EXPECT_EQ(c[0].end, at(4));
  EXPECT_EQ(c[0].cause, gap_cause::occlusion);
  EXPECT_EQ(c[1].start, at(4));
  EXPECT_EQ(c[1].end, at(7));
  EXPECT_EQ(c[1].cause, gap_cause::resetup);
  EXPECT_EQ(c[2].start, at(7));
  EXPECT_EQ(c[2].end, at(9));
  EXPECT_EQ(c[2].cause, gap_cause::link);

  // The service starting: connected (idle) and the first set-up are a re-set-up, clipped to the
  // window; a station still searching at the window's end is an occlusion up to it.
  const std::vector<service::station_event> start{
      change(-1, "disconnected", "idle", "connected: TS60"),
      change(1, "idle", "levelling", "level (auto)"),
      change(3, "target_found", "tracking", "accept (auto)"),
      change(6, "tracking", "searching_target", "lost: tracking shearer"),
  };
  const auto s = service::station_cause_intervals(start, at(0), at(10));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].start, at(0));
  EXPECT_EQ(s[0].end, at(3));
  EXPECT_EQ(s[0].cause, gap_cause::resetup);
  EXPECT_EQ(s[1].start, at(6));
  EXPECT_EQ(s[1].end, at(10));
  EXPECT_EQ(s[1].cause, gap_cause::occlusion);
}

// A: occlusion [2, 4), resetup [6, 8); B: link [3, 7). Both out: [3, 4) (link outranks occlusion)
// and [6, 7) (resetup outranks link).
TEST(Availability, FusedCauses) {
  const std::vector<std::vector<cause_interval>> stations{
      {{at(2), at(4), gap_cause::occlusion}, {at(6), at(8), gap_cause::resetup}},
      {{at(3), at(7), gap_cause::link}},
  };
  const auto f = service::fused_cause_intervals(stations, at(0), at(10));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].start, at(3));
  EXPECT_EQ(f[0].end, at(4));
  EXPECT_EQ(f[0].cause, gap_cause::link);
  EXPECT_EQ(f[1].start, at(6));
  EXPECT_EQ(f[1].end, at(7));
  EXPECT_EQ(f[1].cause, gap_cause::resetup);
}

// Two stations and the fused track: A has a fix every 0.1 s over [0, 20] s except (5, 9), B over
// [2, 20] s; the fused track every 0.05 s over [0, 20] s. Default window [0, 20]: A misses 4 s
// (80 %), B the first 2 s (90 %), the fused track nothing.
TEST(Availability, ReportOfTwoStations) {
  service::availability_inputs in;
  in.stations.push_back({"a",
                         {},
                         {change(5.05, "tracking", "searching_target", "lost: x"),
                          change(8.9, "target_found", "tracking", "accept (auto)")}});
  in.stations.push_back({"b", {}, {}});
  for (int k = 0; k <= 200; ++k) {
    const double s = 0.1 * k;
    if (!(s > 5.0 + 1e-9 && s < 9.0 - 1e-9)) in.stations[0].epochs.push_back({at(s), 0.002, true});
    if (s >= 2.0 - 1e-9) in.stations[1].epochs.push_back({at(s), 0.002, true});
  }
  for (int k = 0; k <= 400; ++k) in.fused.push_back({at(0.05 * k), 0.0015, true});
  const auto j = service::availability_report("shearer", in, std::nullopt, std::nullopt, {});
  ASSERT_TRUE(j);
  EXPECT_EQ((*j)["target"], "shearer");
  EXPECT_DOUBLE_EQ((*j)["window_s"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ((*j)["sigma_h_max"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ((*j)["max_interval_s"].get<double>(), 0.5);
  const auto& a = (*j)["stations"][0];
  EXPECT_EQ(a["source"], "a");
  EXPECT_NEAR(a["fraction"].get<double>(), 0.8, 1e-9);
  EXPECT_NEAR(a["longest_gap"]["duration_s"].get<double>(), 4.0, 1e-9);
  // [5, 5.05) uncovered before the occlusion, [8.9, 9) after it: all occlusion.
  EXPECT_EQ(a["longest_gap"]["cause"], "occlusion");
  EXPECT_NEAR(a["by_cause"]["occlusion"]["seconds"].get<double>(), 4.0, 1e-9);
  EXPECT_EQ(a["by_cause"]["occlusion"]["gaps"], 1);
  EXPECT_EQ(a["gap_count"], 1);
  const auto& b = (*j)["stations"][1];
  EXPECT_NEAR(b["fraction"].get<double>(), 0.9, 1e-9);
  EXPECT_EQ(b["longest_gap"]["cause"], "other");
  EXPECT_DOUBLE_EQ((*j)["fused"]["fraction"].get<double>(), 1.0);
  EXPECT_TRUE((*j)["fused"]["longest_gap"].is_null());
  EXPECT_EQ((*j)["fused"]["source"], "fused");

  const auto md = service::format_availability(*j, service::report_format::markdown);
  EXPECT_NE(md.find("| a | 162 | 162 |"), std::string::npos) << md;
  EXPECT_NE(md.find("80.00"), std::string::npos) << md;
  EXPECT_NE(md.find("| fused |"), std::string::npos) << md;

  EXPECT_FALSE(service::availability_report("x", {}, std::nullopt, std::nullopt, {}));
}

}  // namespace
}  // namespace gyrorts::testing

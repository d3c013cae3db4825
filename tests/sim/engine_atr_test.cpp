// engine_atr_test.cpp: ATR search and fine adjust, the lock following a moving prism (lost in an
// occlusion, lost when too fast), PowerSearch windows and ranges, ATR failure codes.
#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/rpc_tmc.hpp"
#include "drivers/sim/engine.hpp"
#include "sim_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gyrorts::sim {
namespace {

namespace rpc = geocom::rpc;
using test::at;
using test::req;

constexpr std::int64_t auto_inc = 1;
constexpr std::int64_t wait_ms = 100;

struct rig {
  scene s;
  instrument_engine e;
  explicit rig(const nlohmann::json& doc, std::uint64_t seed = 5)
      : s(parse_scene(doc)), e(s, seed) {
    EXPECT_EQ(e.handle(req(rpc::lev_start_levelling), at(0)).reply.rc, 0);
  }
  test::expected_sight sight(const std::string& id, double t) const {
    const auto i = *e.truth().find(id);
    const auto& st = e.truth().station_at(at(t));
    return test::expect_sight(s, st.position, st.orientation, e.truth().mark_at(i, at(t)),
                              e.truth().prisms()[i].params.reflector_height);
  }
  int turn_to(double hz, double v, double t, std::int64_t atr = 0) {
    return e.handle(req(rpc::aut_make_positioning, hz, v, std::int64_t{0}, atr, false), at(t))
        .reply.rc;
  }
  std::int64_t lock_status(double t) {
    return test::integer(e.handle(req(rpc::mot_read_lock_status), at(t)).reply, 0);
  }
  geocom::tmc_get_angle5_reply angles(double t) {
    return *geocom::parse_tmc_get_angle5(e.handle(req(rpc::tmc_get_angle5, auto_inc), at(t)).reply);
  }
};

// When the line of sight from the station to the mover (on E = +30, moving north at 1 m/s from
// N = 0) first passes within 0.2 m of the leg at (+15, +15): computed here, independently.
double first_hidden_time() {
  for (double t = 0.0; t < 30.0; t += 1e-4) {
    if (15.0 * std::abs(30.0 - t) / std::hypot(t, 30.0) < 0.2) return t;
  }
  return -1.0;
}

TEST(EngineAtr, SearchFineAdjustLockAndTrackUntilTheOcclusion) {
  rig r(test::base_scene());
  // Each request goes out when the previous reply has come back (one request in flight).
  double t = 1.0;
  const auto send = [&](const geocom::request& q) {
    auto out = r.e.handle(q, at(t));
    t = to_seconds(out.send_at);
    return out;
  };
  // Point 0.3 deg beside where the mover will be, search a 2 deg window, lock on.
  const auto x = r.sight("mover", 4.0);
  ASSERT_EQ(send(req(rpc::aut_make_positioning, x.hz + geo::deg_to_rad(0.3), x.v, std::int64_t{0},
                     std::int64_t{0}, false))
                .reply.rc,
            0);
  ASSERT_LT(t, 4.0);
  t = 4.0;
  ASSERT_EQ(send(req(rpc::aut_search, geo::deg_to_rad(2.0), geo::deg_to_rad(2.0), false)).reply.rc,
            0);
  ASSERT_EQ(send(req(rpc::aus_set_user_lock_state, true)).reply.rc, 0);
  ASSERT_EQ(send(req(rpc::aut_lock_in)).reply.rc, 0);
  EXPECT_EQ(r.lock_status(t), 1);
  ASSERT_EQ(send(req(rpc::tmc_do_measure, std::int64_t{8}, auto_inc)).reply.rc, 0);
  const double t0 = t;

  const double hidden = first_hidden_time();
  ASSERT_GT(hidden, 29.0);
  const double tol_angle = 6.0 * r.s.rts.angle_sigma;
  int measured = 0;
  for (double tm = t0 + 0.1; tm < hidden - 0.3; tm += 0.1) {
    const auto out = r.e.handle(req(rpc::tmc_get_full_meas, wait_ms, auto_inc), at(tm));
    ASSERT_EQ(out.reply.rc, 0) << tm;
    ASSERT_TRUE(out.observation && out.observation->distance_epoch);
    const double ta = to_seconds(out.observation->angle_epoch);
    const double td = to_seconds(*out.observation->distance_epoch);
    EXPECT_NEAR(ta - td, 0.015, 1e-9);
    const auto angles_truth = r.sight("mover", ta);
    const auto distance_truth = r.sight("mover", td);
    EXPECT_NEAR(geo::angle_difference(test::real(out.reply, 0), angles_truth.hz), 0.0, tol_angle);
    EXPECT_NEAR(test::real(out.reply, 1) - angles_truth.v, 0.0, tol_angle);
    EXPECT_NEAR(test::real(out.reply, 6) - distance_truth.slope, 0.0, 0.005);
    ++measured;
  }
  EXPECT_GT(measured, 200);
  EXPECT_EQ(r.lock_status(hidden - 0.05), 1);
  EXPECT_EQ(r.lock_status(hidden + 0.05), 2);  // prediction, then locked out
  EXPECT_EQ(r.lock_status(hidden + 0.6), 0);
  const auto lost = r.e.handle(req(rpc::tmc_get_full_meas, wait_ms, auto_inc), at(hidden + 0.7));
  EXPECT_EQ(lost.reply.rc, 1285);  // the EDM sees no prism any more
}

TEST(EngineAtr, LockIsLostWhenThePrismMovesTooFast) {
  rig r(test::base_scene());
  const auto x = r.sight("mover", 2.0);
  ASSERT_EQ(r.turn_to(x.hz, x.v, 2.0), 0);
  r.e.handle(req(rpc::aus_set_user_lock_state, true), at(2.0));
  ASSERT_EQ(r.e.handle(req(rpc::aut_lock_in), at(2.0)).reply.rc, 0);
  EXPECT_EQ(r.lock_status(2.5), 1);
  // The mover crosses the line of sight at about 1/30 rad/s (1.9 deg/s): 0.5 deg/s is too slow.
  auto doc = test::base_scene();
  doc["atr"]["max_angular_speed_deg_s"] = 0.5;
  r.e.apply_params(at(2.6), parse_scene(doc));
  EXPECT_EQ(r.lock_status(2.7), 2);
}

TEST(EngineAtr, PowerSearchFindsThePrismsInsideTheWindowAndRange) {
  rig r(test::base_scene());
  const auto t1 = r.sight("T1", 1.0), t2 = r.sight("T2", 1.0);
  const double width = geo::deg_to_rad(3.0);
  ASSERT_EQ(
      r.e.handle(req(rpc::aut_set_search_area, t2.hz, t2.v, width, width, true), at(1)).reply.rc,
      0);
  ASSERT_EQ(r.e.handle(req(rpc::aut_ps_enable_range, true), at(1)).reply.rc, 0);
  const auto search = [&](std::int64_t lo, std::int64_t hi, double t) {
    EXPECT_EQ(r.e.handle(req(rpc::aut_ps_set_range, lo, hi), at(t)).reply.rc, 0);
    return r.e.handle(req(rpc::aut_ps_search_window), at(t)).reply.rc;
  };
  const double tol = 6.0 * r.s.rts.angle_sigma;
  ASSERT_EQ(search(60, 100, 1.0), 0);
  EXPECT_NEAR(geo::angle_difference(r.angles(6.0).hz, t2.hz), 0.0, tol);
  ASSERT_EQ(search(10, 50, 7.0), 0);
  EXPECT_NEAR(geo::angle_difference(r.angles(12.0).hz, t1.hz), 0.0, tol);
  EXPECT_EQ(search(85, 200, 13.0), 8710);
  // From T1, the next prism clockwise in the window is T2.
  ASSERT_EQ(r.e.handle(req(rpc::aut_ps_enable_range, false), at(20)).reply.rc, 0);
  ASSERT_EQ(search(10, 50, 20.0), 0);
  ASSERT_EQ(r.e.handle(req(rpc::aut_ps_search_next, std::int64_t{1}, false), at(25)).reply.rc, 0);
  EXPECT_NEAR(geo::angle_difference(r.angles(30.0).hz, t2.hz), 0.0, tol);
  // A window that holds neither.
  ASSERT_EQ(r.e.handle(req(rpc::aut_set_search_area, t2.hz + 1.0, t2.v, width, width, true), at(31))
                .reply.rc,
            0);
  EXPECT_EQ(r.e.handle(req(rpc::aut_ps_search_window), at(31)).reply.rc, 8710);
}

TEST(EngineAtr, FailureCodes) {
  {
    auto doc = test::base_scene();
    doc["atr"]["success_probability"] = 0.0;
    rig r(doc);
    const auto x = r.sight("T1", 1.0);
    r.turn_to(x.hz, x.v, 1.0);
    EXPECT_EQ(r.e.handle(req(rpc::aut_fine_adjust, 0.01, 0.01, false), at(2)).reply.rc, 8710);
  }
  {
    auto doc = test::base_scene();
    doc["atr"]["false_multiple_probability"] = 1.0;
    rig r(doc);
    const auto x = r.sight("T1", 1.0);
    EXPECT_EQ(r.turn_to(x.hz, x.v, 1.0, 1), 8711);
  }
  {
    // A second prism 0.1 deg beside T1, inside the ATR's field of view.
    auto doc = test::base_scene();
    auto twin = doc["targets"][0];
    twin["id"] = "T1-twin";
    twin["easting"] = twin["easting"].get<double>() + 40.0 * geo::deg_to_rad(0.1) * 0.866;
    twin["northing"] = twin["northing"].get<double>() - 40.0 * geo::deg_to_rad(0.1) * 0.5;
    doc["targets"].push_back(twin);
    rig r(doc);
    const auto x = r.sight("T1", 1.0);
    EXPECT_EQ(r.turn_to(x.hz, x.v, 1.0, 1), 8711);
  }
  rig r(test::base_scene());
  const auto x = r.sight("T1", 1.0);
  ASSERT_EQ(r.turn_to(x.hz + 0.5, x.v, 1.0), 0);
  EXPECT_EQ(r.e.handle(req(rpc::aut_fine_adjust, 0.01, 0.01, false), at(2)).reply.rc, 8710);
  EXPECT_EQ(r.e.handle(req(rpc::aut_lock_in), at(3)).reply.rc, 8714);  // lock not enabled
  EXPECT_EQ(r.turn_to(x.hz, x.v, 4.0, 1), 0);
}

TEST(EngineAtr, OccludedPrismsCannotBeFound) {
  rig r(test::base_scene());
  // At t = 31 s the mover dwells at the far end, behind the leg.
  const auto x = r.sight("mover", 31.0);
  EXPECT_EQ(r.turn_to(x.hz, x.v, 31.0, 1), 8710);
}

}  // namespace
}  // namespace gyrorts::sim

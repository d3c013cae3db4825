// engine_measure_test.cpp: measurements against the truth: noise and resolution statistics, prism
// constant, instrument coordinates, rate limit, tracking epoch skew, face II.
#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/rpc_tmc.hpp"
#include "drivers/sim/engine.hpp"
#include "sim_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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
  int point(const std::string& id, double t) {
    const auto x = sight(id, t);
    return e
        .handle(req(rpc::aut_make_positioning, x.hz, x.v, std::int64_t{1}, std::int64_t{1}, false),
                at(t))
        .reply.rc;
  }
};

TEST(EngineMeasure, NoiseAndResolutionMatchTheScene) {
  rig r(test::base_scene());
  ASSERT_EQ(r.point("T1", 1.0), 0);
  const auto truth = r.sight("T1", 1.0);
  std::vector<double> dhz, dv, ds;
  constexpr int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 + 0.2 * i;
    ASSERT_EQ(r.e.handle(req(rpc::tmc_do_measure, std::int64_t{1}, auto_inc), at(t)).reply.rc, 0);
    const auto m = r.e.handle(req(rpc::tmc_get_simple_mea, wait_ms, auto_inc), at(t + 0.05));
    ASSERT_EQ(m.reply.rc, 0);
    dhz.push_back(geo::angle_difference(test::real(m.reply, 0), truth.hz));
    dv.push_back(test::real(m.reply, 1) - truth.v);
    ds.push_back(test::real(m.reply, 2) - truth.slope);
  }
  const auto& rts = r.s.rts;
  const double q_angle = rts.angle_resolution, q_dist = rts.distance_resolution;
  const double sigma_angle = std::sqrt(rts.angle_sigma * rts.angle_sigma + q_angle * q_angle / 12);
  const double sd = rts.distance_sigma_a + rts.distance_sigma_ppm * 1e-6 * truth.slope;
  const double sigma_dist = std::sqrt(sd * sd + q_dist * q_dist / 12);
  const auto a = test::stats_of(dhz), b = test::stats_of(dv), c = test::stats_of(ds);
  const double root_n = std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(a.sd / sigma_angle, 1.0, 0.08);
  EXPECT_NEAR(b.sd / sigma_angle, 1.0, 0.08);
  EXPECT_NEAR(c.sd / sigma_dist, 1.0, 0.08);
  EXPECT_NEAR(a.mean, 0.0, 4.0 * sigma_angle / root_n);
  EXPECT_NEAR(b.mean, 0.0, 4.0 * sigma_angle / root_n);
  EXPECT_NEAR(c.mean, 0.0, 4.0 * sigma_dist / root_n);
  // Resolution: every value is a multiple of 0.1 mgon or 0.1 mm.
  const auto m = r.e.handle(req(rpc::tmc_get_simple_mea, wait_ms, auto_inc), at(1000.0)).reply;
  const double k = test::real(m, 1) / q_angle;
  EXPECT_NEAR(k, std::round(k), 1e-6);
  const double j = test::real(m, 2) / q_dist;
  EXPECT_NEAR(j, std::round(j), 1e-6);
}

TEST(EngineMeasure, PrismConstantMismatchShiftsTheDistance) {
  rig r(test::base_scene());
  ASSERT_EQ(r.point("T2", 1.0), 0);
  const auto truth = r.sight("T2", 1.0);
  const auto mean_offset = [&](double t0) {
    double sum = 0.0;
    for (int i = 0; i < 50; ++i) {
      const double t = t0 + 0.2 * i;
      r.e.handle(req(rpc::tmc_do_measure, std::int64_t{1}, auto_inc), at(t));
      const auto m = r.e.handle(req(rpc::tmc_get_simple_mea, wait_ms, auto_inc), at(t + 0.05));
      sum += test::real(m.reply, 2) - truth.slope;
    }
    return sum / 50.0;
  };
  EXPECT_NEAR(mean_offset(2.0), -0.0175, 0.0004);  // T2's constant, not set in the instrument
  ASSERT_EQ(r.e.handle(req(rpc::tmc_set_prism_corr, 0.0175), at(20.0)).reply.rc, 0);
  EXPECT_NEAR(mean_offset(21.0), 0.0, 0.0004);
}

TEST(EngineMeasure, InstrumentCoordinatesFromItsOwnSetUp) {
  rig r(test::base_scene());
  ASSERT_EQ(r.point("T1", 1.0), 0);
  const auto truth = r.sight("T1", 1.0);
  const auto& st = r.s.station.position;
  const double omega = r.e.truth().station_at(at(1)).orientation;
  ASSERT_EQ(r.e.handle(req(rpc::tmc_set_orientation, geo::normalize_2pi(truth.hz + omega)), at(1.5))
                .reply.rc,
            0);
  ASSERT_EQ(r.e.handle(req(rpc::tmc_set_station, st.easting, st.northing, st.height,
                           r.s.station.instrument_height),
                       at(1.5))
                .reply.rc,
            0);
  ASSERT_EQ(r.e.handle(req(rpc::tmc_set_height, 0.1), at(1.5)).reply.rc, 0);
  ASSERT_EQ(r.e.handle(req(rpc::tmc_do_measure, std::int64_t{1}, auto_inc), at(2)).reply.rc, 0);
  const auto out = r.e.handle(req(rpc::tmc_get_coordinate, wait_ms, auto_inc), at(2.1));
  auto c = geocom::parse_tmc_get_coordinate(out.reply);
  ASSERT_TRUE(c);
  const auto mark = r.e.truth().mark_at(*r.e.truth().find("T1"), at(2));
  // The instrument reduces neither to the grid nor for curvature: a few mm at 40 m.
  EXPECT_NEAR(c->e, mark.easting, 0.01);
  EXPECT_NEAR(c->n, mark.northing, 0.01);
  EXPECT_NEAR(c->h, mark.height, 0.01);
  for (const double v : {c->e, c->n, c->h}) {
    EXPECT_NEAR(v * 1000.0, std::round(v * 1000.0), 1e-3) << "1 mm coordinate resolution";
  }
}

TEST(EngineMeasure, TrackingIsRateLimitedAndItsDistanceEpochLags) {
  rig r(test::base_scene());
  ASSERT_EQ(r.point("T1", 1.0), 0);
  ASSERT_EQ(r.e.handle(req(rpc::tmc_do_measure, std::int64_t{8}, auto_inc), at(2)).reply.rc, 0);
  const auto first = r.e.handle(req(rpc::tmc_get_full_meas, wait_ms, auto_inc), at(3));
  const auto second = r.e.handle(req(rpc::tmc_get_full_meas, wait_ms, auto_inc), at(3));
  auto a = geocom::parse_tmc_get_full_meas(first.reply);
  auto b = geocom::parse_tmc_get_full_meas(second.reply);
  ASSERT_TRUE(a && b);
  EXPECT_EQ((b->dist_time - a->dist_time).count(), 100);  // 10 Hz at most
  EXPECT_EQ(second.send_at - first.send_at, at(0.1));
  ASSERT_TRUE(first.observation && first.observation->distance_epoch);
  EXPECT_EQ(first.observation->angle_epoch - *first.observation->distance_epoch, at(0.015));
  EXPECT_EQ(a->dist_time.count(), r.e.instrument_ms(*first.observation->distance_epoch));
  EXPECT_EQ(first.send_at, first.observation->angle_epoch + at(0.02));
}

TEST(EngineMeasure, FaceTwoReadings) {
  rig r(test::base_scene());
  ASSERT_EQ(r.point("T1", 1.0), 0);
  const auto truth = r.sight("T1", 1.0);
  ASSERT_EQ(r.e.handle(req(rpc::aut_change_face, std::int64_t{1}, std::int64_t{1}, false), at(2))
                .reply.rc,
            0);
  const auto a = r.e.handle(req(rpc::tmc_get_angle1, auto_inc), at(5)).reply;
  const double tol = 6.0 * r.s.rts.angle_sigma;
  EXPECT_NEAR(geo::angle_difference(test::real(a, 0), truth.hz + geo::pi), 0.0, tol);
  EXPECT_NEAR(test::real(a, 1), geo::two_pi - truth.v, tol);
  EXPECT_EQ(test::integer(a, 8), 1);  // face II
  r.e.handle(req(rpc::tmc_do_measure, std::int64_t{1}, auto_inc), at(6));
  const auto m = r.e.handle(req(rpc::tmc_get_simple_mea, wait_ms, auto_inc), at(6.1)).reply;
  EXPECT_EQ(m.rc, 0);
  EXPECT_NEAR(test::real(m, 2), truth.slope, 0.003);
}

TEST(EngineMeasure, NoPrismInTheBeamGivesAnglesOnly) {
  rig r(test::base_scene());
  ASSERT_EQ(
      r.e.handle(req(rpc::aut_make_positioning, 4.0, 1.0, std::int64_t{0}, std::int64_t{0}, false),
                 at(1))
          .reply.rc,
      0);
  r.e.handle(req(rpc::tmc_do_measure, std::int64_t{1}, auto_inc), at(2));
  const auto m = r.e.handle(req(rpc::tmc_get_full_meas, wait_ms, auto_inc), at(2.1)).reply;
  EXPECT_EQ(m.rc, 1285);
  auto full = geocom::parse_tmc_get_full_meas(m);
  ASSERT_TRUE(full);  // a warning: the angles are valid
  EXPECT_EQ(full->slope_distance, 0.0);
}

}  // namespace
}  // namespace gyrorts::sim

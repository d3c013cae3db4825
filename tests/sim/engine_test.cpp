// engine_test.cpp: the engine sans I/O: protocol answers, levelling, the gyro against the truth
// (statistically), busy/reboot, support advance, determinism.
#include "drivers/sim/engine.hpp"
#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/rpc_vendor.hpp"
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

TEST(Engine, ProtocolAnswers) {
  instrument_engine e(test::base(), 1);
  auto r = e.handle(req(rpc::csv_get_instrument_name), at(1)).reply;
  EXPECT_EQ(r.rc, 0);
  EXPECT_EQ(*geocom::decode_string(r.params.at(0)), "GYRORTS-SIM TS60G");
  geocom::request unknown{4242, 17, {}};
  r = e.handle(unknown, at(1)).reply;
  EXPECT_EQ(r.rc, 3081);
  EXPECT_EQ(r.trid, 17);  // the transaction id is echoed
  EXPECT_EQ(e.undecodable(at(1)).reply.rc, 3080);
  // A missing or mistyped parameter is GRC_IVPARAM.
  EXPECT_EQ(e.handle(req(rpc::tmc_set_prism_corr), at(1)).reply.rc, 2);
  EXPECT_EQ(e.handle(geocom::request{rpc::tmc_set_prism_corr, {}, {"\"x\""}}, at(1)).reply.rc, 2);
  // Every reply leaves no earlier than the scene's latency.
  EXPECT_EQ(e.handle(req(rpc::com_null_proc), at(1)).send_at, at(1.02));
}

// The firmware and device configuration of each family (CSV_GetSWVersion, CSV_GetDeviceConfig),
// and the lock RPCs answering 3081 on an instrument without the lock option.
TEST(Engine, IdentityPerProfileAndTheLockOption) {
  auto s = test::base();
  s.identity.firmware_release = 2;
  s.identity.firmware_version = 11;
  s.identity.firmware_subversion = 4;
  instrument_engine e(s, 1);
  auto fw = e.handle(req(rpc::csv_get_sw_version), at(1)).reply;
  ASSERT_EQ(fw.rc, 0);
  EXPECT_EQ(test::integer(fw, 0), 2);
  EXPECT_EQ(test::integer(fw, 1), 11);
  EXPECT_EQ(test::integer(fw, 2), 4);
  auto device = e.handle(req(rpc::csv_get_device_config), at(1)).reply;
  ASSERT_EQ(device.rc, 0);
  EXPECT_EQ(test::integer(device, 0), s.identity.device_class);
  EXPECT_EQ(test::integer(device, 1), s.identity.device_options);
  // The defaults: a TPS1200 1" (class 203) has no PowerSearch bit (0x800); a TS has it.
  EXPECT_EQ(profile_device_class(instrument_profile::tps1200), 203);
  EXPECT_EQ(profile_device_options(instrument_profile::tps1200) & 0x800, 0);
  EXPECT_EQ(profile_device_options(instrument_profile::ts) & 0xC0C, 0xC0C);
  EXPECT_EQ(e.handle(req(rpc::aus_get_user_lock_state), at(1)).reply.rc, 0);
  s.identity.lock = false;
  instrument_engine no_lock(s, 1);
  for (auto number : {rpc::aus_set_user_lock_state, rpc::aus_get_user_lock_state, rpc::aut_lock_in})
    EXPECT_EQ(no_lock.handle(req(number), at(1)).reply.rc, 3081) << number;
  // The ATR itself is still there.
  EXPECT_EQ(no_lock.handle(req(rpc::aus_set_user_atr_state, std::int64_t{1}), at(1)).reply.rc, 0);
}

TEST(Engine, DoublePrecisionRoundsDoubles) {
  instrument_engine e(test::base(), 1);
  ASSERT_EQ(e.handle(req(rpc::com_set_double_precision, std::int64_t{4}), at(1)).reply.rc, 0);
  const auto r = e.handle(req(rpc::lev_get_status), at(1)).reply;
  for (std::size_t i = 1; i < r.params.size(); ++i) {
    const auto dot = r.params[i].find('.');
    if (dot != std::string::npos) {
      EXPECT_LE(r.params[i].size() - dot - 1, 4u) << r.params[i];
    }
  }
  EXPECT_EQ(test::integer(e.handle(req(rpc::com_get_double_precision), at(1)).reply, 0), 4);
  EXPECT_EQ(e.handle(req(rpc::com_set_double_precision, std::int64_t{16}), at(1)).reply.rc, 2);
}

TEST(Engine, LevellingTakesTheScaledDurationAndCompensates) {
  const auto s = test::base();
  instrument_engine e(s, 1);
  // 949" of tilt is outside the 240" compensator: angles are not fully corrected.
  EXPECT_EQ(e.handle(req(rpc::tmc_get_angle5, auto_inc), at(1)).reply.rc, 1283);
  ASSERT_EQ(e.handle(req(rpc::lev_start_levelling), at(1)).reply.rc, 0);
  const double duration = 60.0 / 1000.0;
  auto status = e.handle(req(rpc::lev_get_status), at(1 + duration / 2)).reply;
  EXPECT_EQ(test::integer(status, 0), 1);
  EXPECT_EQ(e.handle(req(rpc::tmc_get_angle5, auto_inc), at(1 + duration / 2)).reply.rc, 1293);
  status = e.handle(req(rpc::lev_get_status), at(1 + duration * 1.01)).reply;
  EXPECT_EQ(test::integer(status, 0), 2);
  const double tilt = std::hypot(test::real(status, 1), test::real(status, 2));
  EXPECT_LT(tilt, s.rts.compensator_range);
  EXPECT_NEAR(test::real(status, 3), geo::arcsec_to_rad(240.0), 1e-15);
  EXPECT_EQ(e.handle(req(rpc::tmc_get_angle5, auto_inc), at(2)).reply.rc, 0);
}

TEST(Engine, LevellingFailsBeyondTheDevicesRange) {
  auto doc = test::base_scene();
  doc["station"]["tilt_x_arcsec"] = 4.0 * 3600.0;  // 4 degrees, the device takes 3
  instrument_engine e(parse_scene(doc), 1);
  ASSERT_EQ(e.handle(req(rpc::lev_start_levelling), at(1)).reply.rc, 0);
  EXPECT_EQ(test::integer(e.handle(req(rpc::lev_get_status), at(2)).reply, 0), 3);
  // The gyro refuses to run on a tilted instrument.
  EXPECT_EQ(e.handle(req(rpc::gyr_start_north_seek), at(2)).reply.rc, 22);
}

// One north seek at t: returns omega from Eq. 2 with the given constant, minus the true omega.
double orientation_error(instrument_engine& e, double t, double constant, const scene& s) {
  EXPECT_EQ(e.handle(req(rpc::gyr_start_north_seek), at(t)).reply.rc, 0);
  const auto running = e.handle(req(rpc::gyr_get_north_seek_result), at(t + 0.1)).reply;
  EXPECT_EQ(test::integer(running, 0), 1);
  const auto out = e.handle(req(rpc::gyr_get_north_seek_result), at(t + 0.31));
  auto result = geocom::parse_gyr_get_north_seek_result(out.reply);
  EXPECT_TRUE(result);
  EXPECT_EQ(result->state, geocom::north_seek_state::done);
  EXPECT_EQ(result->elapsed, std::chrono::milliseconds(300000));  // scene time, not wall time
  EXPECT_NEAR(result->sigma, geo::arcsec_to_rad(25.0), 1e-15);
  const auto& st = e.truth().station_at(at(t)).position;
  const double omega = geo::orientation_from_gyro(result->hz, result->gyro_azimuth, constant,
                                                  test::convergence_for(s, st));
  return geo::angle_difference(omega, e.truth().station_at(at(t)).orientation);
}

TEST(Engine, NorthSeekReturnsTrueNorthThroughTheConstantAndTheConvergence) {
  const auto s = test::base();
  instrument_engine e(s, 11);
  ASSERT_EQ(e.handle(req(rpc::lev_start_levelling), at(0)).reply.rc, 0);
  std::vector<double> with_true, with_nominal;
  constexpr int runs = 400;
  for (int i = 0; i < runs; ++i) {
    const double t = 1.0 + i;
    with_true.push_back(orientation_error(e, t, s.gyro.true_constant, s));
    with_nominal.push_back(orientation_error(e, t + 0.5, s.gyro.nominal_constant, s));
  }
  const auto a = test::stats_of(with_true);
  const auto b = test::stats_of(with_nominal);
  const double sigma = s.gyro.run_sigma;
  const double se = sigma / std::sqrt(runs);
  EXPECT_NEAR(a.mean, 0.0, 4.0 * se);
  EXPECT_NEAR(a.sd / sigma, 1.0, 0.15);
  // The certificate's constant is 10" short of the truth: omega comes out 10" short.
  EXPECT_NEAR(b.mean, s.gyro.nominal_constant - s.gyro.true_constant, 4.0 * se);
  EXPECT_NEAR(b.sd / sigma, 1.0, 0.15);
}

TEST(Engine, RebootIsBusyThenForgetsTheSetUp) {
  const auto s = test::base();
  instrument_engine e(s, 1);
  ASSERT_EQ(e.handle(req(rpc::tmc_set_station, 1.0, 2.0, 3.0, 0.5), at(1)).reply.rc, 0);
  ASSERT_EQ(e.handle(req(rpc::tmc_set_orientation, 1.0), at(1)).reply.rc, 0);
  EXPECT_NEAR(e.truth().station_at(at(1)).orientation, s.station.orientation - 1.0 + geo::two_pi,
              1e-12);
  ASSERT_EQ(e.handle(req(rpc::aus_set_user_lock_state, true), at(1)).reply.rc, 0);
  e.reboot(at(2), 10.0);  // 10 s of scene time at 1000x: 10 ms
  EXPECT_EQ(e.handle(req(rpc::com_null_proc), at(2.005)).reply.rc, 1293);
  EXPECT_EQ(e.handle(req(rpc::tmc_get_station), at(2.005)).reply.rc, 1293);
  const auto station = e.handle(req(rpc::tmc_get_station), at(2.011)).reply;
  EXPECT_EQ(station.rc, 0);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(test::real(station, i), 0.0);
  EXPECT_FALSE(*geocom::decode_bool(
      e.handle(req(rpc::aus_get_user_lock_state), at(2.02)).reply.params.at(0)));
  EXPECT_NEAR(e.truth().station_at(at(2.02)).orientation, s.station.orientation, 1e-12);
  // The instrument clock restarts when it is up again.
  EXPECT_EQ(e.instrument_ms(at(2.010)), 0);
}

TEST(Engine, SupportAdvanceTiltsTheInstrumentAndMovesTheStation) {
  const auto s = test::base();
  instrument_engine e(s, 3);
  ASSERT_EQ(e.handle(req(rpc::lev_start_levelling), at(0)).reply.rc, 0);
  ASSERT_EQ(test::integer(e.handle(req(rpc::lev_get_status), at(1)).reply, 0), 2);
  const auto before = e.handle(req(rpc::lev_get_status), at(1)).reply;
  e.advance(at(2), std::nullopt);
  const auto after = e.handle(req(rpc::lev_get_status), at(2.1)).reply;
  EXPECT_EQ(test::integer(after, 0), 0);  // not level any more
  const double jump = std::hypot(test::real(after, 1) - test::real(before, 1),
                                 test::real(after, 2) - test::real(before, 2));
  EXPECT_GT(jump, geo::arcsec_to_rad(10.0));
  const auto& st = e.truth().station_at(at(3)).position;
  EXPECT_NEAR(std::hypot(st.northing - s.station.position.northing,
                         st.easting - s.station.position.easting),
              0.8, 1e-9);
}

std::vector<std::string> script_bytes(std::uint64_t seed) {
  instrument_engine e(test::base(), seed);
  std::vector<std::string> out;
  const auto send = [&](const geocom::request& r, double t) {
    out.push_back(geocom::encode_reply(e.handle(r, at(t)).reply));
  };
  send(req(rpc::lev_start_levelling), 0.0);
  send(req(rpc::lev_get_status), 1.0);
  send(req(rpc::gyr_start_north_seek), 1.0);
  send(req(rpc::gyr_get_north_seek_result), 2.0);
  const auto& st = e.truth().station_at(at(2)).position;
  const auto t1 = e.truth().mark_at(*e.truth().find("T1"), at(2));
  const auto sight =
      test::expect_sight(e.current_scene(), st, e.truth().station_at(at(2)).orientation, t1, 0.1);
  send(req(rpc::aut_make_positioning, sight.hz, sight.v, std::int64_t{0}, std::int64_t{1}, false),
       2.0);
  for (int i = 0; i < 20; ++i) {
    send(req(rpc::tmc_do_measure, std::int64_t{1}, auto_inc), 3.0 + i);
    send(req(rpc::tmc_get_simple_mea, std::int64_t{100}, auto_inc), 3.5 + i);
  }
  return out;
}

TEST(Engine, SameSeedAndRequestsGiveTheSameBytes) {
  const auto a = script_bytes(99);
  EXPECT_EQ(a, script_bytes(99));
  EXPECT_NE(a, script_bytes(100));
}

}  // namespace
}  // namespace gyrorts::sim

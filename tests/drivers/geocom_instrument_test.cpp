// geocom_instrument_test.cpp: the instrument operations against a scripted GeoCOM instrument.
#include "drivers/geocom/geocom_instrument.hpp"
#include "drivers/geocom/rpc.hpp"
#include "tests/drivers/scripted_peer.hpp"

#include <boost/asio/co_spawn.hpp>

#include <gtest/gtest.h>

#include <map>

namespace gyrorts::geocom {
namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;
using testing::answer;
using testing::scripted_peer;
using testing::seen_request;
using testing::step;

// A small fake instrument: fixed answers, levelling and north seek that finish after two polls.
struct fake_instrument {
  int level_polls = 0;
  int seek_polls = 0;
  int full_meas_rc = 0;
  bool identity_rpcs = true;     // CSV_GetSWVersion and CSV_GetDeviceConfig answered, else 3081
  bool lock = true;              // the lock RPCs answered, else 3081 (no lock option)
  std::int64_t dist_age_ms = 0;  // how old the distance is when TMC_GetFullMeas answers
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  std::int64_t now_ms() const {
    return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                                 start)
               .count() +
           1'000'000;
  }

  std::vector<step> operator()(const seen_request& r) {
    const request& q = r.parsed;
    switch (q.rpc) {
      case rpc::csv_get_instrument_name:
        return {answer(q, 0, {"\"TS60\""})};
      case rpc::csv_get_instrument_no:
        return {answer(q, 0, {"1234567"})};
      case rpc::com_get_sw_version:
        return {answer(q, 0, {"7", "2", "1"})};
      case rpc::csv_get_sw_version:
        if (!identity_rpcs) return {answer(q, 3081)};
        return {answer(q, 0, {"1", "51", "1"})};
      case rpc::csv_get_device_config:
        if (!identity_rpcs) return {answer(q, 3081)};
        return {answer(q, 0, {"203", "2060"})};
      case rpc::aus_set_user_lock_state:
      case rpc::aut_lock_in:
        return {answer(q, lock ? 0 : 3081)};
      case rpc::aus_get_user_lock_state:
        if (!lock) return {answer(q, 3081)};
        return {answer(q, 0, {"0"})};
      case rpc::lev_get_status: {
        const int state = level_polls++ < 2 ? 1 : 2;
        return {answer(q, 0, {std::to_string(state), "0.0001", "-0.00005", "0.0007"})};
      }
      case rpc::gyr_get_north_seek_result: {
        if (seek_polls++ < 2) return {answer(q, 0, {"1", "0", "0", "0", "1000"})};
        return {answer(q, 0, {"2", "0.75", "1.25", "0.000436", "481000"})};
      }
      case rpc::tmc_get_angle5:
        return {answer(q, 0, {"3.25", "1.5"})};
      case rpc::mot_read_lock_status:
        return {answer(q, 0, {"1"})};
      case rpc::tmc_get_full_meas:
        if (full_meas_rc == 1292) return {answer(q, 1292)};
        return {answer(q, full_meas_rc,
                       {"0.5", "1.5", "0.0000048", "0.0001", "-0.0002", "0.00001", "76.588",
                        std::to_string(now_ms() - dist_age_ms)})};
      case rpc::aut_fine_adjust:
        return {answer(q, 8716)};  // a warning: the operation still succeeds
      case rpc::aut_search:
        return {answer(q, 8710)};  // no target
      default:
        return {answer(q, 0)};
    }
  }
};

config fast_config(std::uint16_t port) {
  config c;
  c.port = port;
  c.timeout.poll_interval = 5ms;
  c.latency = 2ms;
  c.reconnect_attempts = 1;
  return c;
}

template <class Body>
void run(asio::io_context& io, geocom_instrument& inst, Body body) {
  bool done = false;
  asio::co_spawn(
      inst.executor(),
      [&]() -> asio::awaitable<void> {
        co_await body();
        done = true;
        io.stop();
      },
      [](std::exception_ptr e) {
        if (e) std::rethrow_exception(e);
      });
  io.run_for(20s);
  ASSERT_TRUE(done);
}

std::vector<std::string> wires(const scripted_peer& peer) {
  std::vector<std::string> out;
  for (const auto& r : peer.requests()) out.push_back(r.wire);
  return out;
}

TEST(GeocomInstrument, ConnectIdentifyLevelNorthSeek) {
  asio::io_context io;
  fake_instrument fake;
  scripted_peer peer(io, std::ref(fake));
  geocom_instrument inst(io.get_executor(), fast_config(peer.port()));
  run(io, inst, [&]() -> asio::awaitable<void> {
    EXPECT_TRUE(co_await inst.connect());
    EXPECT_TRUE(inst.is_connected());
    auto id = co_await inst.identify();
    EXPECT_TRUE(id);
    if (id) {
      EXPECT_EQ(id->name, "TS60");
      EXPECT_EQ(id->serial, "1234567");
      EXPECT_EQ(id->sw_version, "7.2.1");
      EXPECT_EQ(id->firmware, "1.51.1");
      EXPECT_EQ(id->device_class, 203);
      EXPECT_EQ(id->device_options, 2060u);
    }
    auto lev = co_await inst.level();
    EXPECT_TRUE(lev);
    if (lev) {
      EXPECT_TRUE(lev->level);
      EXPECT_EQ(lev->compensator_range_rad, 0.0007);
    }
    auto seek = co_await inst.north_seek();
    EXPECT_TRUE(seek);
    if (seek) {
      EXPECT_EQ(seek->hz, 0.75);
      EXPECT_EQ(seek->gyro_azimuth, 1.25);
      EXPECT_EQ(seek->sigma, 0.000436);
      EXPECT_EQ(seek->duration, 481000ms);
    }
  });
  const std::vector<std::string> expected{
      "%R1Q,107,0:15",  "%R1Q,5004,1:",   "%R1Q,5003,2:",   "%R1Q,110,3:",    "%R1Q,5034,4:",
      "%R1Q,5035,5:",   "%R1Q,31004,6:",  "%R1Q,31003,7:",  "%R1Q,31003,8:",  "%R1Q,31003,9:",
      "%R1Q,31001,10:", "%R1Q,31002,11:", "%R1Q,31002,12:", "%R1Q,31002,13:",
  };
  EXPECT_EQ(wires(peer), expected);
}

// An instrument that answers neither CSV_GetSWVersion nor CSV_GetDeviceConfig is identified all
// the same, without them.
TEST(GeocomInstrument, IdentifyWithoutFirmwareAndDeviceConfig) {
  asio::io_context io;
  fake_instrument fake;
  fake.identity_rpcs = false;
  scripted_peer peer(io, std::ref(fake));
  geocom_instrument inst(io.get_executor(), fast_config(peer.port()));
  run(io, inst, [&]() -> asio::awaitable<void> {
    EXPECT_TRUE(co_await inst.connect());
    auto id = co_await inst.identify();
    EXPECT_TRUE(id);
    if (id) {
      EXPECT_EQ(id->name, "TS60");
      EXPECT_EQ(id->sw_version, "7.2.1");
      EXPECT_EQ(id->firmware, "");
      EXPECT_FALSE(id->device_class);
      EXPECT_FALSE(id->device_options);
    }
  });
}

// Without the lock option (its RPCs answer 3081): the probe says so, lock_in sights the prism
// (AUT_FineAdjust), tracking turns the ATR mode on instead of starting continuous distances, and
// every measurement sights the prism again and measures a single distance.
TEST(GeocomInstrument, WithoutALockEveryMeasurementSightsThePrism) {
  asio::io_context io;
  fake_instrument fake;
  fake.lock = false;
  scripted_peer peer(io, std::ref(fake));
  config c = fast_config(peer.port());
  c.double_precision = -1;  // not sent
  geocom_instrument inst(io.get_executor(), c);
  std::size_t probe_requests = 0;
  run(io, inst, [&]() -> asio::awaitable<void> {
    EXPECT_TRUE(co_await inst.connect());
    auto caps = co_await inst.probe();
    EXPECT_TRUE(caps);
    if (caps) {
      EXPECT_FALSE(caps->lock);
      EXPECT_TRUE(caps->gyro);
    }
    probe_requests = peer.requests().size();
    EXPECT_TRUE(co_await inst.set_edm_mode(drivers::edm_mode::tracking_continuous));
    EXPECT_TRUE(co_await inst.lock_in());
    EXPECT_TRUE(co_await inst.start_tracking());
    for (int i = 0; i < 2; ++i) {
      auto m = co_await inst.measure();
      EXPECT_TRUE(m);
      if (m) EXPECT_EQ(m->slope, 76.588);
    }
    EXPECT_TRUE(co_await inst.stop_tracking());
  });
  auto all = wires(peer);
  ASSERT_GE(all.size(), probe_requests);
  const std::vector<std::string> after_probe(all.begin() + static_cast<long>(probe_requests),
                                             all.end());
  const auto n = probe_requests;
  auto q = [n](int rpc, std::size_t i, const std::string& params) {
    return "%R1Q," + std::to_string(rpc) + "," + std::to_string(n + i) + ":" + params;
  };
  const std::vector<std::string> expected{
      q(2020, 0, "7"),            // continuous distances, as set for tracking
      q(9037, 1, "0.02,0.02,0"),  // lock_in: a sight, no AUS_SetUserLockState
      q(2020, 2, "2"),            // start_tracking: single distances again
      q(18005, 3, "1"),           // and the ATR mode on
      q(9037, 4, "0.02,0.02,0"),  // measurement 1: a sight,
      q(2008, 5, "1,1"),          // a distance,
      q(2167, 6, "1000,1"),       // and the angles with it
      q(9037, 7, "0.02,0.02,0"),  // measurement 2
      q(2008, 8, "1,1"),         q(2167, 9, "1000,1"),
      q(18005, 10, "0"),  // stop_tracking: the ATR mode off, nothing else to stop
  };
  EXPECT_EQ(after_probe, expected);
}

TEST(GeocomInstrument, PointingSearchesAndLock) {
  asio::io_context io;
  fake_instrument fake;
  scripted_peer peer(io, std::ref(fake));
  config c = fast_config(peer.port());
  c.double_precision = -1;  // not sent
  geocom_instrument inst(io.get_executor(), c);
  run(io, inst, [&]() -> asio::awaitable<void> {
    EXPECT_TRUE(co_await inst.connect());
    EXPECT_TRUE(co_await inst.point_at(0.75, 1.625));
    EXPECT_TRUE(co_await inst.fine_adjust({0.03125, 0.015625}));  // rc 8716 is a warning
    auto no_target = co_await inst.search({0.125, 0.0625});
    EXPECT_FALSE(no_target);
    if (!no_target) {
      EXPECT_EQ(no_target.error(), errc::aut_no_target);
    }
    EXPECT_TRUE(co_await inst.power_search({0.25, 0.125}, 2.5, 150.2));
    EXPECT_TRUE(co_await inst.lock_in());
    auto locked = co_await inst.lock_status();
    EXPECT_TRUE(locked && *locked);
    EXPECT_TRUE(co_await inst.set_prism_constant(-0.0175));
    EXPECT_TRUE(co_await inst.set_edm_mode(drivers::edm_mode::tracking_continuous));
  });
  const std::vector<std::string> expected{
      "%R1Q,9027,0:0.75,1.625,1,0,0",
      "%R1Q,9037,1:0.0625,0.03125,0",
      "%R1Q,9029,2:0.25,0.125,0",
      "%R1Q,2107,3:1",
      "%R1Q,9043,4:3.25,1.5,0.5,0.25,1",
      "%R1Q,9048,5:1",
      "%R1Q,9047,6:2,151",
      "%R1Q,9052,7:",
      "%R1Q,18007,8:1",
      "%R1Q,9013,9:",
      "%R1Q,6021,10:",
      "%R1Q,2024,11:-0.0175",
      "%R1Q,2020,12:7",
  };
  EXPECT_EQ(wires(peer), expected);
}

TEST(GeocomInstrument, MeasureMapsInstrumentTime) {
  asio::io_context io;
  fake_instrument fake;
  scripted_peer peer(io, std::ref(fake));
  config c = fast_config(peer.port());
  c.double_precision = -1;
  geocom_instrument inst(io.get_executor(), c);
  run(io, inst, [&]() -> asio::awaitable<void> {
    EXPECT_TRUE(co_await inst.connect());
    auto fresh = co_await inst.measure();
    EXPECT_TRUE(fresh);
    if (!fresh) co_return;
    EXPECT_EQ(fresh->hz, 0.5);
    EXPECT_EQ(fresh->v, 1.5);
    EXPECT_EQ(fresh->slope, 76.588);
    EXPECT_EQ(fresh->cross_incline, 0.0001);
    EXPECT_FALSE(fresh->warning);
    // The first sample defines the offset: its epoch is its receipt minus the latency.
    EXPECT_EQ(fresh->measured_at, fresh->received_at - 2ms);

    fake.dist_age_ms = 400;  // the next distance was taken 400 ms before the reply
    auto old = co_await inst.measure();
    EXPECT_TRUE(old);
    if (!old) co_return;
    const auto expected = old->received_at - 400ms - 2ms;
    const auto error = old->measured_at - expected;
    EXPECT_LT(std::chrono::abs(error), 50ms);  // loopback jitter of the two replies

    fake.full_meas_rc = 1285;  // angles only
    auto angles = co_await inst.measure();
    EXPECT_TRUE(angles);
    if (!angles) co_return;
    EXPECT_FALSE(angles->slope);
    EXPECT_TRUE(angles->warning);
    EXPECT_EQ(angles->measured_at, angles->received_at - 2ms);

    fake.full_meas_rc = 1288;  // angles only, not fully corrected: no distance either
    auto not_corrected = co_await inst.measure();
    EXPECT_TRUE(not_corrected);
    if (!not_corrected) co_return;
    EXPECT_FALSE(not_corrected->slope);
    EXPECT_TRUE(not_corrected->warning);

    fake.full_meas_rc = 1284;  // accuracy not guaranteed: the distance is still there
    auto unguaranteed = co_await inst.measure();
    EXPECT_TRUE(unguaranteed);
    if (!unguaranteed) co_return;
    EXPECT_EQ(unguaranteed->slope, 76.588);

    fake.full_meas_rc = 1292;
    auto failed = co_await inst.measure();
    EXPECT_FALSE(failed);
    if (!failed) {
      EXPECT_EQ(failed.error(), errc::tmc_dist_error);
    }

    EXPECT_TRUE(co_await inst.start_tracking());
    fake.full_meas_rc = 0;
    EXPECT_TRUE(co_await inst.measure());  // tracking: no TMC_DoMeasure before it
    EXPECT_TRUE(co_await inst.stop_tracking());
  });
  const auto w = wires(peer);
  ASSERT_EQ(w.size(), 16u);
  EXPECT_EQ(w[0], "%R1Q,2008,0:1,1");
  EXPECT_EQ(w[1], "%R1Q,2167,1:1000,1");
  EXPECT_EQ(w[12], "%R1Q,2008,12:2,1");
  EXPECT_EQ(w[13], "%R1Q,2167,13:1000,1");
  EXPECT_EQ(w[14], "%R1Q,2008,14:0,1");
  EXPECT_EQ(w[15], "%R1Q,18007,15:0");
}

TEST(GeocomInstrument, VendorFailureAndLevellingTimeout) {
  asio::io_context io;
  int polls = 0;
  scripted_peer peer(io, [&](const seen_request& r) {
    if (r.parsed.rpc == rpc::gyr_get_north_seek_result) {
      return std::vector<step>{answer(r.parsed, 0, {"3", "0", "0", "0", "20"})};
    }
    if (r.parsed.rpc == rpc::lev_get_status) {
      ++polls;
      return std::vector<step>{answer(r.parsed, 0, {"1", "0.01", "0.01", "0.0007"})};
    }
    return std::vector<step>{answer(r.parsed, 0)};
  });
  config c = fast_config(peer.port());
  c.double_precision = -1;
  c.timeout.levelling = 60ms;
  c.timeout.poll_interval = 10ms;
  geocom_instrument inst(io.get_executor(), c);
  run(io, inst, [&]() -> asio::awaitable<void> {
    auto seek = co_await inst.north_seek();
    EXPECT_FALSE(seek);
    if (!seek) {
      EXPECT_EQ(seek.error(), client_errc::vendor_failed);
    }
    auto lev = co_await inst.level();
    EXPECT_FALSE(lev);
    if (!lev) {
      EXPECT_EQ(lev.error(), client_errc::timeout);
    }
  });
  EXPECT_GE(polls, 2);
}

// A link that dropped is opened again before the next request, and the settings the service
// relies on go first on the new link: double precision, the prism constant and the EDM mode last
// set.
TEST(GeocomInstrument, TheSettingsAreSentAgainOnEveryNewLink) {
  asio::io_context io;
  fake_instrument fake;
  int lock_reads = 0;
  scripted_peer peer(io, [&](const seen_request& r) -> std::vector<step> {
    // The first lock status read hangs up instead of answering: the link drops.
    if (r.parsed.rpc == rpc::mot_read_lock_status && lock_reads++ == 0) return {{"", 0ms, true}};
    return fake(r);
  });
  auto cfg = fast_config(peer.port());
  cfg.double_precision = 9;
  geocom_instrument inst(io.get_executor(), cfg);
  run(io, inst, [&]() -> asio::awaitable<void> {
    EXPECT_TRUE(co_await inst.connect());
    EXPECT_TRUE(co_await inst.set_prism_constant(0.0175));
    EXPECT_TRUE(co_await inst.set_edm_mode(drivers::edm_mode::tracking_continuous));
    EXPECT_FALSE(co_await inst.lock_status());  // the link drops under it
    EXPECT_FALSE(inst.is_connected());
    EXPECT_TRUE(co_await inst.lock_status());  // on a new link
  });
  std::vector<std::string> second;
  for (const auto& r : peer.requests())
    if (r.connection == 1) second.push_back(r.wire.substr(0, r.wire.find(',', 5)));
  // COM_SetDoublePrecision, TMC_SetPrismCorr, TMC_SetEdmMode, then the request itself
  // (MOT_ReadLockStatus), each with its own transaction id.
  const std::vector<std::string> expected{"%R1Q,107", "%R1Q,2024", "%R1Q,2020", "%R1Q,6021"};
  EXPECT_EQ(second, expected);
  EXPECT_EQ(peer.connections(), 2);
}

}  // namespace
}  // namespace gyrorts::geocom

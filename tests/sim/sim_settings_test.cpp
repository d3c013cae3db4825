// sim_settings_test.cpp: after the simulator reboots (its settings back to their defaults) and the
// link is opened anew, the project's driver sends its settings again before anything else, so the
// replies come at the precision it asked for and with its prism constant.
#include "drivers/geocom/rpc_com.hpp"
#include "drivers/geocom/rpc_tmc.hpp"
#include "sim_integration_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

namespace gyrorts::sim {
namespace {

using namespace std::chrono_literals;
using test::client;

// Decimals of the first angle of a TMC_GetAngle5 reply, as written on the wire.
std::size_t decimals_of_hz(client& c) {
  const auto r = c(c.instrument.client().call(
      geocom::tmc_get_angle5_request(geocom::incline_prg::automatic), 3s));
  if (!r || r->message.params.empty()) {
    ADD_FAILURE() << "no angles";
    return 0;
  }
  const std::string& hz = r->message.params.front();
  const auto dot = hz.find('.');
  return dot == std::string::npos ? 0 : hz.size() - dot - 1;
}

std::int64_t precision_of(client& c) {
  const auto r = c(c.instrument.client().call(geocom::com_get_double_precision_request(), 3s));
  const auto parsed = r ? geocom::parse_com_get_double_precision(r->message)
                        : geocom::result<geocom::com_get_double_precision_reply>(r.error());
  return parsed ? parsed->digits : -1;
}

double prism_constant_of(client& c) {
  const auto r = c(c.instrument.client().call(geocom::tmc_get_prism_corr_request(), 3s));
  const auto parsed = r ? geocom::parse_tmc_get_prism_corr(r->message)
                        : geocom::result<geocom::tmc_get_prism_corr_reply>(r.error());
  return parsed ? parsed->prism_constant : -99.0;
}

TEST(SimSettings, AfterARebootAndANewLinkTheDriverSendsItsSettingsAgain) {
  const auto dir = test::scratch_dir("settings");
  test::sim_process sim({"--scene", test::shipped_scene("paper-2023.json"), "--listen",
                         "127.0.0.1:0", "--control", "127.0.0.1:0"},
                        dir + "/stderr.txt");
  ASSERT_NE(sim.geocom_port(), 0) << sim.start_line();
  const auto control = sim.control_port();
  auto cfg = test::client_config(sim.geocom_port());
  cfg.double_precision = 4;  // not the instrument's default (15), so a reset shows
  client c(cfg);
  ASSERT_TRUE(c(c.instrument.connect()));
  ASSERT_TRUE(c(c.instrument.set_prism_constant(0.0175)));
  ASSERT_EQ(precision_of(c), 4);
  EXPECT_LE(decimals_of_hz(c), 4u);
  EXPECT_DOUBLE_EQ(prism_constant_of(c), 0.0175);

  // The instrument reboots (its settings back to the defaults), and the link drops with it.
  ASSERT_EQ(test::http(control, "POST", "/fault/reboot", R"({"busy_s": 20})").status, 200);
  for (int i = 0; i < 100 && test::http(control, "GET", "/status").body.value("busy", true); ++i)
    std::this_thread::sleep_for(20ms);  // 20 s of scene time at 100x: 0.2 s
  ASSERT_FALSE(test::http(control, "GET", "/status").body.value("busy", true));
  ASSERT_EQ(test::http(control, "POST", "/fault/drop").body["dropped"], true);

  // The first operation finds the link gone; the next one opens a new link and sends the settings
  // first; the raw replies show them.
  const auto dropped = c(c.instrument.lock_status());
  ASSERT_FALSE(dropped);
  EXPECT_EQ(dropped.error(), drivers::instrument_condition::link_lost);
  ASSERT_TRUE(c(c.instrument.lock_status()));
  EXPECT_EQ(precision_of(c), 4);
  EXPECT_LE(decimals_of_hz(c), 4u);
  EXPECT_DOUBLE_EQ(prism_constant_of(c), 0.0175);
  EXPECT_EQ(test::http(control, "GET", "/status").body["connections"], 2);
  EXPECT_EQ(sim.stop(SIGINT), 0);
}

}  // namespace
}  // namespace gyrorts::sim

// sim_protocol_test.cpp: gyrorts-sim as a process on the wire: start line, GeoCOM answers byte
// for byte, one client at a time, determinism across runs, signals and exit codes.
#include "drivers/geocom/rpc.hpp"
#include "drivers/sim/scene.hpp"
#include "drivers/sim/simulator.hpp"
#include "sim_integration_support.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <thread>

namespace gyrorts::sim {
namespace {

using namespace std::chrono_literals;
namespace rpc = geocom::rpc;

std::vector<std::string> base_args(const std::string& scene) {
  return {"--scene", scene, "--listen", "127.0.0.1:0", "--control", "127.0.0.1:0"};
}

TEST(SimProtocol, StartLineAndWireAnswers) {
  const auto dir = test::scratch_dir("protocol");
  test::sim_process sim(base_args(test::shipped_scene("demo-face.json")), dir + "/stderr.txt");
  EXPECT_TRUE(std::regex_match(
      sim.start_line(),
      std::regex(R"(\{"geocom_port":(\d+),"control_port":\d+,"geocom_ports":\{"face-1":\1\}\})")))
      << sim.start_line();
  test::raw_client a(sim.geocom_port());
  // A bare LF gets no reply: the first reply is the NullProc's.
  a.send("\n");
  EXPECT_EQ(a.call("%R1Q,0:\r\n"), "%R1P,0,0:0\r\n");
  EXPECT_FALSE(a.line(300ms));
  EXPECT_EQ(a.call("%R1Q,4242,9:\r\n"), "%R1P,0,9:3081\r\n");
  EXPECT_EQ(a.call("%R1Q,abc:\r\n"), "%R1P,0,0:3080\r\n");
  EXPECT_EQ(a.call("%R1Q,5003,3:\r\n"), "%R1P,0,3:0,3004711\r\n");
  const auto crc_reply = a.call(geocom::encode_request({rpc::com_null_proc, 4, {}}, true));
  EXPECT_TRUE(geocom::parse_reply(crc_reply));
  EXPECT_TRUE(has_crc_field(crc_reply)) << crc_reply;
  // Fragments of one request, one byte at a time.
  for (const char ch : std::string("%R1Q,5004:\r\n")) a.send(std::string(1, ch));
  EXPECT_EQ(a.line(), "%R1P,0,0:0,\"GYRORTS-SIM TS60G\"\r\n");

  // One client at a time: a second connection takes the line, the first sees EOF.
  test::raw_client b(sim.geocom_port());
  EXPECT_EQ(b.call("%R1Q,0:\r\n"), "%R1P,0,0:0\r\n");
  EXPECT_EQ(a.line(2s), "EOF");
  EXPECT_EQ(sim.stop(SIGTERM), 0);
}

// Scripted requests with waits long enough that no reply depends on the moment it was asked.
std::pair<std::vector<std::string>, std::vector<std::string>> transcript(std::uint64_t seed,
                                                                         const std::string& name) {
  const auto dir = test::scratch_dir(name);
  const auto log_path = dir + "/truth.jsonl";
  auto args = base_args(test::shipped_scene("paper-2023.json"));
  args.insert(args.end(), {"--truth-log", log_path, "--seed", std::to_string(seed)});
  test::sim_process sim(args, dir + "/stderr.txt");
  std::vector<std::string> replies;
  if (sim.geocom_port() == 0) return {};
  test::http(sim.control_port(), "POST", "/params",
             R"({"time_scale": 1000, "rts": {"max_rate_hz": 50}})");
  const auto s = load_scene(test::shipped_scene("paper-2023.json"));
  const auto truth = test::http(sim.control_port(), "GET", "/truth").body;
  test::raw_client c(sim.geocom_port());
  const auto ask = [&](std::uint32_t number, std::vector<std::string> params = {}) {
    replies.push_back(c.call(test::request_line(number, params)));
  };
  ask(rpc::csv_get_instrument_name);
  ask(rpc::csv_get_instrument_no);
  ask(rpc::com_get_sw_version);
  ask(rpc::lev_start_levelling);
  std::this_thread::sleep_for(200ms);  // 60 s of scene time at 1000x
  ask(rpc::lev_get_status);
  ask(rpc::gyr_start_north_seek);
  std::this_thread::sleep_for(600ms);  // 300 s of scene time
  ask(rpc::gyr_get_north_seek_result);
  const auto& st = truth["station"];
  const auto& bs1 = truth["control_points"][0];
  const auto x =
      test::expect_sight(s, {st["northing"], st["easting"], st["height"]}, st["orientation_rad"],
                         {bs1["northing"], bs1["easting"], bs1["height"]}, 0.0);
  ask(rpc::aut_make_positioning,
      {geocom::encode_double(x.hz), geocom::encode_double(x.v), "1", "1", "0"});
  for (int i = 0; i < 20; ++i) {
    ask(rpc::tmc_do_measure, {"1", "1"});
    ask(rpc::tmc_get_simple_mea, {"500", "1"});
  }
  ask(rpc::tmc_quick_dist);
  ask(rpc::aut_search, {"0.1", "0.1", "0"});
  ask(rpc::aut_ps_search_window);
  ask(rpc::tmc_get_angle5, {"1"});
  ask(4242);
  replies.push_back(c.call("%R1Q,bad\r\n"));
  sim.stop();
  // The truth log without its time stamps.
  std::vector<std::string> log;
  for (auto line : test::read_json_lines(log_path)) {
    for (const char* key : {"t", "t_distance", "instrument_ms"}) line.erase(key);
    log.push_back(line.dump());
  }
  return {replies, log};
}

TEST(SimProtocol, SameSeedAndRequestsGiveTheSameBytes) {
  const auto first = transcript(77, "det-a");
  const auto second = transcript(77, "det-b");
  const auto other = transcript(78, "det-c");
  ASSERT_EQ(first.first.size(), 54u);
  EXPECT_EQ(first.first, second.first);
  EXPECT_EQ(first.second, second.second);
  EXPECT_GE(first.second.size(), 22u);
  EXPECT_NE(first.first, other.first);
  // The levelling and the north seek finished in the scripted waits.
  EXPECT_EQ(first.first[4].substr(0, 13), "%R1P,0,0:0,2,");
  EXPECT_EQ(first.first[6].substr(0, 13), "%R1P,0,0:0,2,");
}

TEST(SimProtocol, SignalsAndExitCodes) {
  const auto dir = test::scratch_dir("process");
  {
    test::sim_process sim(base_args(test::shipped_scene("paper-2023.json")), "");
    ASSERT_NE(sim.geocom_port(), 0);
    EXPECT_EQ(sim.stop(SIGINT), 0);
  }
  {
    test::sim_process sim(
        {"--scene", test::shipped_scene("paper-2023.json"), "--listen", "127.0.0.1:0"}, "");
    EXPECT_TRUE(std::regex_match(
        sim.start_line(),
        std::regex(
            R"(\{"geocom_port":(\d+),"control_port":null,"geocom_ports":\{"rts-1":\1\}\})")));
    EXPECT_EQ(sim.stop(SIGTERM), 0);
  }
  {
    auto doc = test::base_scene();
    doc["rts"]["angle_sigma_arcsec"] = "fine";
    std::ofstream(dir + "/bad.json") << doc.dump();
    test::sim_process sim(base_args(dir + "/bad.json"), dir + "/bad.txt");
    EXPECT_EQ(sim.wait(), 2);
    std::ifstream err(dir + "/bad.txt");
    const std::string text((std::istreambuf_iterator<char>(err)), {});
    EXPECT_NE(text.find("/rts/angle_sigma_arcsec"), std::string::npos) << text;
  }
  {
    test::sim_process sim({"--scene", "x.json"}, "");
    EXPECT_EQ(sim.wait(), 2);
  }
  {
    boost::asio::io_context io;
    boost::asio::ip::tcp::acceptor busy(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
    const auto port = std::to_string(busy.local_endpoint().port());
    test::sim_process sim(
        {"--scene", test::shipped_scene("paper-2023.json"), "--listen", "127.0.0.1:" + port}, "");
    EXPECT_EQ(sim.wait(), 1);
  }
}

}  // namespace
}  // namespace gyrorts::sim

// instruction_table_test.cpp: every instruction in every state a station rests in, against the
// simulator: valid ones move as the transition table says, the others are refused and change
// nothing.
#include "sim_harness.hpp"

#include "service/errors.hpp"
#include "service/station/state_machine.hpp"

#include <gtest/gtest.h>

#include <boost/asio/ip/tcp.hpp>

namespace gyrorts::testing {
namespace {

using service::station_event_kind;
using service::station_state;

service::service_config manual_config(std::uint16_t port) {
  auto doc = read_json(std::string(GYRORTS_SOURCE_DIR) + "/config/paper-2023.json");
  doc["stations"][0]["instrument"]["port"] = port;
  doc["stations"][0]["automatic"] = false;
  return service::parse_config(doc);
}

station_state state_of(service_harness& h) {
  return h.nodes().find("rts-1")->view().state;
}

bool wait_state(service_harness& h, std::initializer_list<station_state> wanted,
                std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto s = state_of(h);
    for (auto w : wanted)
      if (s == w) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Every instruction the table does not allow in `state` is refused, naming the state.
void expect_refusals(service_harness& h, station_state state) {
  ASSERT_EQ(state_of(h), state);
  int refused = 0;
  for (std::size_t i = 0; i < service::station_event_count; ++i) {
    const auto event = static_cast<station_event_kind>(i);
    if (!service::is_instruction(event) || service::next_state(state, event)) continue;
    const std::string name(service::to_string(event));
    const auto r =
        h.command("rts-1", name,
                  event == station_event_kind::search_target ? std::optional<std::string>("508-1")
                                                             : std::nullopt);
    ASSERT_FALSE(r.has_value()) << name << " accepted in " << service::to_string(state);
    EXPECT_EQ(r.error().code, service::make_error_code(service::errc::invalid_in_state)) << name;
    EXPECT_NE(r.error().message.find(std::string(service::to_string(state))), std::string::npos)
        << r.error().message;
    EXPECT_EQ(state_of(h), state) << "refused " << name << " changed the state";
    ++refused;
  }
  EXPECT_GT(refused, 0);
}

// A valid instruction answers with the table's next state.
void expect_move(service_harness& h, const std::string& name, station_state to,
                 std::optional<std::string> target = std::nullopt) {
  const auto from = state_of(h);
  const auto event = service::parse_instruction(name);
  ASSERT_TRUE(event.has_value()) << name;
  ASSERT_EQ(service::next_state(from, *event), to) << "the table disagrees with the test";
  const auto r = h.command("rts-1", name, std::move(target));
  ASSERT_TRUE(r.has_value()) << name << ": " << r.error().message;
  EXPECT_EQ(*r, service::to_string(to));
}

TEST(InstructionTable, DisconnectedRefusesEveryInstruction) {
  // A port nothing listens on: the station stays disconnected, retrying with backoff.
  boost::asio::io_context io;
  boost::asio::ip::tcp::acceptor probe(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
  const auto port = probe.local_endpoint().port();
  probe.close();
  service_harness h(manual_config(port));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  expect_refusals(h, station_state::disconnected);
}

TEST(InstructionTable, EveryRestingStateAgainstTheSimulator) {
  const auto dir = temp_dir("instructions");
  sim_process sim(std::string(GYRORTS_SOURCE_DIR) + "/config/scenes/paper-2023.json",
                  dir / "truth.jsonl");
  service_harness h(manual_config(sim.geocom_port));
  ASSERT_TRUE(wait_state(h, {station_state::idle}));
  expect_refusals(h, station_state::idle);
  expect_move(h, "level", station_state::levelling);
  ASSERT_TRUE(wait_state(h, {station_state::ready_for_control_point}, std::chrono::seconds(90)));
  expect_refusals(h, station_state::ready_for_control_point);

  const auto find_control_point = [&] {
    for (int attempt = 0; attempt < 5; ++attempt) {
      expect_move(h, "search_control_point", station_state::searching_control_point);
      if (wait_state(h, {station_state::control_point_found}, std::chrono::seconds(30)))
        return true;
    }
    return false;
  };
  ASSERT_TRUE(find_control_point());
  expect_refusals(h, station_state::control_point_found);
  expect_move(h, "refuse", station_state::ready_for_control_point);
  ASSERT_TRUE(find_control_point());
  expect_move(h, "accept", station_state::registering_control_point);
  ASSERT_TRUE(wait_state(h, {station_state::set_up}));
  expect_refusals(h, station_state::set_up);

  // An unknown target is refused with its own error, and changes nothing.
  const auto unknown = h.command("rts-1", "search_target", "no-such-prism");
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.error().code, service::make_error_code(service::errc::unknown_target));
  EXPECT_EQ(state_of(h), station_state::set_up);

  bool found = false;
  for (int attempt = 0; attempt < 5 && !found; ++attempt) {
    expect_move(h, "search_target", station_state::searching_target, "508-2");
    found = wait_state(h, {station_state::target_found}, std::chrono::seconds(30));
  }
  ASSERT_TRUE(found);
  expect_refusals(h, station_state::target_found);
  expect_move(h, "accept", station_state::tracking);
  ASSERT_TRUE(h.wait_for([](const auto& fixes, const auto&) { return fixes.size() >= 3; },
                         std::chrono::seconds(30)));
  expect_refusals(h, station_state::tracking);
  EXPECT_EQ(h.fixes().back().target, "508-2");
  expect_move(h, "stop", station_state::set_up);
  expect_move(h, "moved", station_state::levelling);
  EXPECT_FALSE(h.nodes().find("rts-1")->view().setup.has_value())
      << "a moved station must not keep its set-up";
  ASSERT_TRUE(wait_state(h, {station_state::ready_for_control_point}, std::chrono::seconds(90)));
  expect_move(h, "reset", station_state::idle);

  // Every state change was published as an event with a reason.
  const auto events = h.events();
  ASSERT_FALSE(events.empty());
  for (const auto& e : events) EXPECT_FALSE(e.reason.empty());
}

}  // namespace
}  // namespace gyrorts::testing

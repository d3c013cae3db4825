// publisher_broker_test.cpp: the MQTT publisher against a real Mosquitto: QoS 1 messages in flight
// are resent after a reconnect, a full outbox drops its oldest, statuses are retained, mqtts://
// checks the broker's certificate.
#include "service/hub/fix_hub.hpp"
#include "service/mqtt/publisher.hpp"
#include "tests/mqtt/broker.hpp"

#include <gtest/gtest.h>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/use_future.hpp>
#include <nlohmann/json.hpp>

#include <set>

namespace gyrorts::mqtt_test {
namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gyrorts-mqtt-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

template <class F>
bool eventually(F&& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// The publisher on an io_context of its own thread, as `gyrorts serve` runs it on the api's.
class rig {
 public:
  rig(std::uint16_t port, std::size_t outbox, std::chrono::milliseconds backoff,
      const std::string& site, const std::string& ca_file = "") {
    service::mqtt::publisher_options o;
    o.connection.broker = {"127.0.0.1", port, !ca_file.empty()};
    o.connection.ca_file = ca_file;
    o.connection.client_id = "gyrorts-test-" + site;
    o.connection.keepalive_s = 5;
    o.connection.backoff_first = backoff;
    o.connection.backoff_cap = backoff;
    o.topic_prefix = "gyrorts-test";
    o.site = site;
    o.outbox_capacity = outbox;
    o.stations = {"a"};
    o.log = [this](const std::string& line) {
      const std::lock_guard lock(mutex_);
      log_.push_back(line);
    };
    publisher = std::make_unique<service::mqtt::publisher>(io_.get_executor(), std::move(o));
    thread_ = std::thread([this] { io_.run(); });
    publisher->start();
  }
  ~rig() {
    work_.reset();
    if (!stopped_) shutdown(1s);
    io_.stop();
    thread_.join();
  }
  void shutdown(std::chrono::milliseconds grace) {
    stopped_ = true;
    asio::co_spawn(io_, publisher->shutdown(grace), asio::use_future).get();
  }
  // A fix of station "a" with `seq`, published through the hub as `gyrorts serve` does.
  void fix(std::int64_t seq) {
    service::fix f;
    f.station = "a";
    f.target = "shearer";
    f.seq = seq;
    f.measured_at = service::clock::now();
    f.received_at = f.measured_at;
    publisher->publish_fix(hub_.publish(f));
  }
  void state(const std::string& from, const std::string& to) {
    service::station_event e;
    e.station = "a";
    e.t = service::clock::now();
    e.from_state = from;
    e.state = to;
    e.reason = "test";
    publisher->publish_event(e, hub_.publish(e));
  }
  std::vector<std::string> log() {
    const std::lock_guard lock(mutex_);
    return log_;
  }

 private:
  asio::io_context io_;  // first: it outlives the publisher's strand
  asio::executor_work_guard<asio::io_context::executor_type> work_ = asio::make_work_guard(io_);
  service::fix_hub hub_;
  std::thread thread_;
  bool stopped_ = false;
  std::mutex mutex_;
  std::vector<std::string> log_;

 public:
  std::unique_ptr<service::mqtt::publisher> publisher;
};

std::set<std::int64_t> seqs_of(const std::vector<received>& messages) {
  std::set<std::int64_t> out;
  for (const auto& m : messages) {
    const auto j = nlohmann::json::parse(m.payload, nullptr, false);
    if (j.is_object() && j.contains("seq")) out.insert(j["seq"].get<std::int64_t>());
  }
  return out;
}

// libmosquitto's promise, checked: messages sent at QoS 1 and not acknowledged when the
// connection went are sent again once it is back. The broker is stopped (SIGSTOP) so that ten
// fixes are written to its socket and never acknowledged, then killed: that broker never delivered
// them to anyone. A new broker on the same port, with a subscriber in place before the publisher's
// next attempt (the backoff is 4 s here), gets all ten.
TEST(MqttPublisher, QosOneMessagesInFlightAreResentAfterAReconnect) {
  const auto dir = scratch("resend");
  broker b(dir / "broker");
  rig r(b.port, 1000, 4000ms, "resend");
  ASSERT_TRUE(eventually([&] { return r.publisher->stats().connected; }, 10s));
  ASSERT_TRUE(eventually([&] { return r.publisher->stats().in_flight == 0; }, 10s));
  b.pause();
  for (int seq = 1; seq <= 10; ++seq) r.fix(seq);
  ASSERT_TRUE(eventually([&] { return r.publisher->stats().in_flight == 10; }, 10s))
      << "in flight: " << r.publisher->stats().in_flight;
  EXPECT_EQ(r.publisher->stats().queued, 0u);
  b.kill();
  ASSERT_TRUE(eventually([&] { return !r.publisher->stats().connected; }, 10s));

  b.start();
  subscriber sub(dir, "sub", b.port, "gyrorts-test/resend/#");
  ASSERT_TRUE(sub.ready("gyrorts-test/resend/probe"));
  ASSERT_EQ(r.publisher->stats().connections, 1u)
      << "the publisher reconnected before the subscriber was in place: inconclusive";

  ASSERT_TRUE(
      eventually([&] { return seqs_of(sub.on("gyrorts-test/resend/a/fix")).size() == 10; }, 20s))
      << seqs_of(sub.on("gyrorts-test/resend/a/fix")).size() << " of 10 received";
  EXPECT_TRUE(eventually([&] { return r.publisher->stats().in_flight == 0; }, 10s));
  const auto s = r.publisher->stats();
  EXPECT_EQ(s.connections, 2u);
  EXPECT_EQ(s.dropped, 0u);
  EXPECT_GE(s.published, 10u);
}

// The broker accepts the TCP connection but answers nothing (SIGSTOP): the publisher is not
// connected, its outbox of 16 takes 100 fixes and keeps the newest 16, counting 84 drops with a
// log line. Once the broker answers, exactly those 16 arrive, in order.
TEST(MqttPublisher, AFullOutboxDropsTheOldestAndTheNewestArrive) {
  const auto dir = scratch("drop");
  broker b(dir / "broker");
  subscriber sub(dir, "sub", b.port, "gyrorts-test/drop/#");
  ASSERT_TRUE(sub.ready("gyrorts-test/drop/probe"));
  b.pause();
  rig r(b.port, 16, 250ms, "drop");
  for (int seq = 1; seq <= 100; ++seq) r.fix(seq);
  auto s = r.publisher->stats();
  EXPECT_FALSE(s.connected);
  EXPECT_EQ(s.dropped, 84u);
  EXPECT_EQ(s.queued, 16u);
  b.resume();
  ASSERT_TRUE(eventually([&] { return sub.on("gyrorts-test/drop/a/fix").size() >= 16; }, 20s));
  std::vector<std::int64_t> got;
  for (const auto& m : sub.on("gyrorts-test/drop/a/fix"))
    got.push_back(nlohmann::json::parse(m.payload)["seq"].get<std::int64_t>());
  std::vector<std::int64_t> newest;
  for (int seq = 85; seq <= 100; ++seq) newest.push_back(seq);
  EXPECT_EQ(got, newest);
  EXPECT_EQ(r.publisher->stats().dropped, 84u);
  bool logged = false;
  for (const auto& line : r.log())
    logged = logged || (line.find("outbox full") != std::string::npos &&
                        line.find("gyrorts_mqtt_dropped_total") != std::string::npos);
  EXPECT_TRUE(logged) << "no log line says the outbox dropped messages";
}

// State changes are retained with the hub's JSON; statuses follow the station's instrument link
// and the service; a clean shutdown leaves both offline (not by the will: by messages of its own).
TEST(MqttPublisher, StateAndStatusesAreRetainedAndTheShutdownSaysOffline) {
  const auto dir = scratch("retain");
  broker b(dir / "broker");
  rig r(b.port, 1000, 250ms, "retain");
  ASSERT_TRUE(eventually([&] { return r.publisher->stats().connected; }, 10s));
  r.state("disconnected", "idle");
  r.state("idle", "levelling");
  ASSERT_TRUE(eventually(
      [&] {
        const auto s = r.publisher->stats();
        return s.queued == 0 && s.in_flight == 0;
      },
      10s));
  const auto state = retained_on(dir, b.port, "gyrorts-test/retain/a/state");
  ASSERT_TRUE(state);
  const auto j = nlohmann::json::parse(*state);
  EXPECT_EQ(j["type"], "state");
  EXPECT_EQ(j["state"], "levelling");
  EXPECT_EQ(retained_on(dir, b.port, "gyrorts-test/retain/a/status"), "online");
  EXPECT_EQ(retained_on(dir, b.port, "gyrorts-test/retain/service/status"), "online");

  r.shutdown(5s);
  EXPECT_EQ(retained_on(dir, b.port, "gyrorts-test/retain/a/status"), "offline");
  EXPECT_EQ(retained_on(dir, b.port, "gyrorts-test/retain/service/status"), "offline");
  EXPECT_EQ(r.publisher->stats().queued, 0u);
}

// mqtts:// with a CA file: the publisher reaches a broker's TLS listener whose certificate that CA
// signed (the fixes arrive, read by mosquitto_sub on the broker's plain listener), and refuses one
// that another CA signed (nothing arrives, the publisher never says it is connected).
TEST(MqttPublisher, MqttsVerifiesTheBrokerAgainstTheCaFile) {
  const auto dir = scratch("tls");
  const auto server = self_signed_certificate(dir / "certs", "server");
  const auto stranger = self_signed_certificate(dir / "certs", "stranger");
  broker b(dir / "broker", false, server);
  subscriber sub(dir, "sub", b.port, "gyrorts-test/#");
  ASSERT_TRUE(sub.ready("gyrorts-test/probe"));
  {
    rig r(b.tls_port, 100, 200ms, "tls-ok", server.cert.string());
    ASSERT_TRUE(eventually([&] { return r.publisher->stats().connected; }, 20s));
    for (std::int64_t seq = 1; seq <= 5; ++seq) r.fix(seq);
    ASSERT_TRUE(
        eventually([&] { return seqs_of(sub.on("gyrorts-test/tls-ok/a/fix")).size() == 5; }, 20s));
    EXPECT_EQ(seqs_of(sub.on("gyrorts-test/tls-ok/a/fix")),
              (std::set<std::int64_t>{1, 2, 3, 4, 5}));
  }
  {
    rig r(b.tls_port, 100, 200ms, "tls-refused", stranger.cert.string());
    for (std::int64_t seq = 1; seq <= 5; ++seq) r.fix(seq);
    std::this_thread::sleep_for(3s);  // several attempts at the 200 ms backoff
    EXPECT_FALSE(r.publisher->stats().connected);
    EXPECT_TRUE(sub.on("gyrorts-test/tls-refused/a/fix").empty());
  }
}

}  // namespace
}  // namespace gyrorts::mqtt_test

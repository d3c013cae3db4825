// serve_broker_test.cpp: `gyrorts serve` publishing to a real Mosquitto, observed with
// mosquitto_sub: every seq on fix, the retained state, the last will on SIGKILL, a broker restart
// at QoS 1.
#include "tests/e2e/e2e_harness.hpp"
#include "tests/mqtt/broker.hpp"
#include "tests/support/geographiclib_oracle.hpp"

#include <gtest/gtest.h>

#include <set>

namespace gyrorts::e2e {
namespace {

using mqtt_test::broker;
using mqtt_test::retained_on;
using mqtt_test::subscriber;
using namespace std::chrono_literals;

constexpr const char* prefix = "gyrorts-e2e";

// The demo face's simulator and `gyrorts serve` publishing to `b` (site id unique to the test).
struct mqtt_site {
  explicit mqtt_site(broker& b, double rate_hz = 20)
      : site_id(unique_id("site")),
        station(unique_id("st")),
        target(unique_id("tg")),
        sim(dir, "sim", demo_scene(rate_hz)) {
    config = demo_config(dir, {{station, sim.geocom_port}}, target, rate_hz);
    config["site"]["id"] = site_id;
    config["mqtt"] = {{"url", b.url()},
                      {"client_id", "gyrorts-" + site_id},
                      {"topic_prefix", prefix},
                      {"keepalive_s", 5}};
  }
  ~mqtt_site() {
    if (::testing::Test::HasFailure()) dir.keep();
  }
  void start() {
    serve = std::make_unique<serve_process>(dir, config);
    ws = std::make_unique<ws_stream>(serve->port, stream_target(station));
  }
  std::string topic(const std::string& leaf) const {
    return std::string(prefix) + "/" + site_id + "/" + station + "/" + leaf;
  }
  std::string service_status() const {
    return std::string(prefix) + "/" + site_id + "/service/status";
  }
  std::string site_filter() const { return std::string(prefix) + "/" + site_id + "/#"; }
  bool flowing(std::size_t n, std::chrono::seconds timeout) {
    return fixes_flow(*ws, station, fixes_of(ws->messages(), station).size(), n, timeout);
  }

  scratch_dir dir;
  std::string site_id, station, target;
  sim_process sim;
  json config;
  std::unique_ptr<serve_process> serve;
  std::unique_ptr<ws_stream> ws;
};

// The fix seqs of `messages` (each payload the stream's JSON form).
std::multiset<std::int64_t> seqs_in(const std::vector<mqtt_test::received>& messages) {
  std::multiset<std::int64_t> out;
  for (const auto& m : messages) {
    const auto j = json::parse(m.payload, nullptr, false);
    if (j.is_object() && j.value("type", "") == "fix") out.insert(j["seq"].get<std::int64_t>());
  }
  return out;
}

std::vector<std::int64_t> stored_seqs(const std::string& station) {
  std::vector<std::int64_t> out;
  for (const auto& r : db_fixes(db_url(), station)) out.push_back(r.seq);
  return out;
}

TEST(MqttServe, EverySeqArrivesOnFixAndStateIsRetainedForALateSubscriber) {
  scratch_dir bdir;
  broker b(bdir.path());
  mqtt_site site(b);
  subscriber sub(site.dir.path(), "sub", b.port, site.site_filter());
  ASSERT_TRUE(sub.ready(std::string(prefix) + "/" + site.site_id + "/probe"));
  site.start();
  ASSERT_TRUE(site.flowing(60, 120s)) << "the station did not track";

  // A subscriber that comes late gets the last state change, retained, and the statuses.
  const auto state = retained_on(site.dir.path(), b.port, site.topic("state"));
  ASSERT_TRUE(state) << "no retained state";
  const auto j = json::parse(*state);
  EXPECT_EQ(j["type"], "state");
  EXPECT_EQ(j["station"], site.station);
  EXPECT_EQ(j["state"], "tracking");
  EXPECT_EQ(retained_on(site.dir.path(), b.port, site.topic("status")), "online");
  EXPECT_EQ(retained_on(site.dir.path(), b.port, site.service_status()), "online");

  const auto streamed = fixes_of(site.ws->messages(), site.station);
  ASSERT_EQ(site.serve->stop(), 0);
  const auto stored = stored_seqs(site.station);
  ASSERT_GE(stored.size(), 60u);
  ASSERT_TRUE(
      eventually([&] { return seqs_in(sub.on(site.topic("fix"))).size() >= stored.size(); }, 20s));
  const auto got = seqs_in(sub.on(site.topic("fix")));
  std::vector<std::int64_t> missing;
  for (const auto seq : stored)
    if (got.count(seq) == 0) missing.push_back(seq);
  EXPECT_TRUE(missing.empty()) << missing.size() << " of " << stored.size()
                               << " stored seqs not received on fix, first " << missing.front();
  EXPECT_EQ(got.size(), stored.size()) << "seqs received that were not stored, or twice";

  // The payload is the stream's JSON form of the same fix.
  std::map<std::int64_t, json> by_seq;
  for (const auto& m : sub.on(site.topic("fix"))) {
    auto f = json::parse(m.payload);
    by_seq[f["seq"].get<std::int64_t>()] = f;
  }
  std::size_t compared = 0;
  for (const auto& f : streamed) {
    const auto it = by_seq.find(f["seq"].get<std::int64_t>());
    if (it == by_seq.end()) continue;
    EXPECT_EQ(it->second, f);
    ++compared;
  }
  EXPECT_GE(compared, 60u);
  // Its geodetic position is GeographicLib's for its grid position (EPSG:4548, central meridian
  // 117 E, of the demo face), to 1e-9 degrees.
  std::vector<std::pair<double, double>> grid;
  for (const auto& [seq, f] : by_seq)
    grid.emplace_back(f["northing"].get<double>(), f["easting"].get<double>());
  const auto oracle = test::oracle_inverse(test::tm_zone{117.0}, grid);
  ASSERT_EQ(oracle.size(), by_seq.size());
  std::size_t i = 0;
  for (const auto& [seq, f] : by_seq) {
    EXPECT_NEAR(f["latitude"].get<double>(), oracle[i].lat_deg, 1e-9) << "seq " << seq;
    EXPECT_NEAR(f["longitude"].get<double>(), oracle[i].lon_deg, 1e-9) << "seq " << seq;
    EXPECT_DOUBLE_EQ(f["ellipsoidal_height"].get<double>(), f["height"].get<double>())
        << "seq " << seq;  // no geoid_separation configured
    ++i;
  }

  // A clean shutdown: the station and the service say offline themselves.
  EXPECT_EQ(retained_on(site.dir.path(), b.port, site.topic("status")), "offline");
  EXPECT_EQ(retained_on(site.dir.path(), b.port, site.service_status()), "offline");
}

TEST(MqttServe, SigkillOfServeMakesTheServiceStatusOfflineByTheLastWill) {
  scratch_dir bdir;
  broker b(bdir.path());
  mqtt_site site(b, 5);
  site.start();
  ASSERT_TRUE(eventually(
      [&] { return retained_on(site.dir.path(), b.port, site.service_status(), 1) == "online"; },
      30s));
  subscriber sub(site.dir.path(), "sub", b.port, site.service_status());
  ASSERT_TRUE(eventually([&] { return !sub.on(site.service_status()).empty(); }, 10s));
  ASSERT_EQ(sub.on(site.service_status()).back().payload, "online");
  site.serve->kill();
  ASSERT_TRUE(eventually(
      [&] {
        const auto m = sub.on(site.service_status());
        return !m.empty() && m.back().payload == "offline";
      },
      20s))
      << "the broker did not publish the will";
  EXPECT_EQ(retained_on(site.dir.path(), b.port, site.service_status()), "offline");
}

// The broker stops (SIGTERM, its database saved) while the station tracks and starts again on the
// same port. The subscriber has a persistent session at QoS 1, so what the broker took while it was
// away is kept for it; the service's outbox holds what the broker could not take. After the run,
// no stored seq is missing on fix beyond what gyrorts_mqtt_dropped_total counts.
TEST(MqttServe, ABrokerRestartMidRunLosesNoFixBeyondTheDroppedCount) {
  scratch_dir bdir;
  broker b(bdir.path(), /*persistence=*/true);
  mqtt_site site(b);
  const std::string sub_id = "sub-" + site.site_id;
  subscriber sub(site.dir.path(), "sub", b.port, site.site_filter(), {"-c", "-i", sub_id});
  ASSERT_TRUE(sub.ready(std::string(prefix) + "/" + site.site_id + "/probe"));
  site.start();
  ASSERT_TRUE(site.flowing(40, 120s)) << "the station did not track";

  ASSERT_EQ(b.stop(), 0);
  ASSERT_TRUE(
      eventually([&] { return metric(site.serve->port, "gyrorts_mqtt_connected") == 0; }, 20s));
  // Fixes pile up in the outbox while the broker is away.
  ASSERT_TRUE(site.flowing(30, 30s));
  EXPECT_GT(metric(site.serve->port, "gyrorts_mqtt_outbox_depth"), 0);
  b.start();
  ASSERT_TRUE(eventually(
      [&] {
        return metric(site.serve->port, "gyrorts_mqtt_connected") == 1 &&
               metric(site.serve->port, "gyrorts_mqtt_connections_total") >= 2 &&
               metric(site.serve->port, "gyrorts_mqtt_outbox_depth") == 0;
      },
      30s));
  ASSERT_TRUE(site.flowing(40, 30s));
  const auto dropped = metric(site.serve->port, "gyrorts_mqtt_dropped_total");
  ASSERT_EQ(site.serve->stop(), 0);

  const auto stored = stored_seqs(site.station);
  ASSERT_GE(stored.size(), 110u);
  eventually([&] { return seqs_in(sub.on(site.topic("fix"))).size() >= stored.size(); }, 30s);
  const auto got = seqs_in(sub.on(site.topic("fix")));
  std::vector<std::int64_t> missing;
  for (const auto seq : stored)
    if (got.count(seq) == 0) missing.push_back(seq);
  std::printf(
      "broker restart: %zu fixes stored, %zu distinct received (%zu messages), %zu "
      "missing, %.0f dropped by the outbox\n",
      stored.size(), std::set<std::int64_t>(got.begin(), got.end()).size(), got.size(),
      missing.size(), dropped);
  ASSERT_GE(dropped, 0);
  EXPECT_LE(static_cast<double>(missing.size()), dropped)
      << missing.size() << " fixes lost beyond the " << dropped << " the outbox dropped, first "
      << (missing.empty() ? 0 : missing.front());
}

}  // namespace
}  // namespace gyrorts::e2e

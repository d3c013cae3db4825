// mqtt_config_test.cpp: the mqtt block and site.id: defaults, and each bad value refused by its
// key.
#include "api/metrics.hpp"
#include "service/config/config.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace gyrorts::service {
namespace {

nlohmann::json minimal() {
  return nlohmann::json::parse(R"({
    "site": {"lat": 39.5, "lon": 116.8},
    "control_points": [{"id": "BS1", "northing": 4372000.0, "easting": 482000.0, "height": -480.0}],
    "targets": [{"id": "shearer-1", "region": {"from_northing": 4372100, "from_easting": 482000,
                 "to_northing": 4372300, "to_easting": 482000}}],
    "stations": [{"id": "face-1", "approximate": {"northing": 4372050, "easting": 481990,
                  "height": -480}, "control_points": ["BS1"], "targets": ["shearer-1"]}],
    "mqtt": {"url": "mqtt://127.0.0.1:1883"}
  })");
}

std::string error_of(const nlohmann::json& doc) {
  try {
    parse_config(doc);
  } catch (const config_error& e) {
    return e.key();
  }
  return "<no error>";
}

TEST(MqttConfig, NoBlockNoMqtt) {
  auto doc = minimal();
  doc.erase("mqtt");
  const auto c = parse_config(doc);
  EXPECT_FALSE(c.mqtt.has_value());
  EXPECT_EQ(c.site.id, "site");
}

TEST(MqttConfig, TheDocumentedDefaults) {
  const auto c = parse_config(minimal());
  ASSERT_TRUE(c.mqtt);
  EXPECT_EQ(c.mqtt->broker.host, "127.0.0.1");
  EXPECT_EQ(c.mqtt->broker.port, 1883);
  EXPECT_FALSE(c.mqtt->broker.tls);
  EXPECT_EQ(c.mqtt->client_id, "gyrorts-site");
  EXPECT_EQ(c.mqtt->topic_prefix, "gyrorts");
  EXPECT_EQ(c.mqtt->qos, 1);
  EXPECT_EQ(c.mqtt->keepalive_s, 30);
  EXPECT_EQ(c.mqtt->outbox_size, 10000u);
  EXPECT_EQ(c.mqtt->username, "");
}

TEST(MqttConfig, EveryKeyRead) {
  auto doc = minimal();
  doc["site"]["id"] = "longwall-8";
  doc["mqtt"] = {{"url", "mqtts://broker:8884"},
                 {"ca_file", "/etc/ssl/mine-ca.pem"},
                 {"client_id", "gyrorts-a"},
                 {"username", "u"},
                 {"password", "p"},
                 {"topic_prefix", "mine/gyrorts"},
                 {"qos", 0},
                 {"keepalive_s", 10},
                 {"outbox_size", 64}};
  const auto c = parse_config(doc);
  EXPECT_EQ(c.site.id, "longwall-8");
  EXPECT_TRUE(c.mqtt->broker.tls);
  EXPECT_EQ(c.mqtt->broker.port, 8884);
  EXPECT_EQ(c.mqtt->ca_file, "/etc/ssl/mine-ca.pem");
  EXPECT_EQ(c.mqtt->client_id, "gyrorts-a");
  EXPECT_EQ(c.mqtt->password, "p");
  EXPECT_EQ(c.mqtt->topic_prefix, "mine/gyrorts");
  EXPECT_EQ(c.mqtt->qos, 0);
  EXPECT_EQ(c.mqtt->keepalive_s, 10);
  EXPECT_EQ(c.mqtt->outbox_size, 64u);
}

TEST(MqttConfig, TheClientIdFollowsTheSite) {
  auto doc = minimal();
  doc["site"]["id"] = "north";
  EXPECT_EQ(parse_config(doc).mqtt->client_id, "gyrorts-north");
}

TEST(MqttConfig, BadValuesNameTheirKey) {
  const std::vector<std::pair<nlohmann::json, std::string>> cases = {
      {{{"url", "tcp://x"}}, "/mqtt/url"},
      {{{"url", "mqtt://x:0"}}, "/mqtt/url"},
      {nlohmann::json::object(), "/mqtt/url"},
      {{{"url", "mqtt://x"}, {"ca_file", "/ca.pem"}}, "/mqtt/ca_file"},
      {{{"url", "mqtt://x"}, {"qos", 2}}, "/mqtt/qos"},
      {{{"url", "mqtt://x"}, {"qos", "1"}}, "/mqtt/qos"},
      {{{"url", "mqtt://x"}, {"keepalive_s", 1}}, "/mqtt/keepalive_s"},
      {{{"url", "mqtt://x"}, {"outbox_size", 0}}, "/mqtt/outbox_size"},
      {{{"url", "mqtt://x"}, {"topic_prefix", "a/#"}}, "/mqtt/topic_prefix"},
      {{{"url", "mqtt://x"}, {"topic_prefix", "/a"}}, "/mqtt/topic_prefix"},
      {{{"url", "mqtt://x"}, {"client_id", ""}}, "/mqtt/client_id"},
      {{{"url", "mqtt://x"}, {"password", "p"}}, "/mqtt/password"},
      {{{"url", "mqtt://x"}, {"qso", 1}}, "/mqtt/qso"},
  };
  for (const auto& [block, key] : cases) {
    auto doc = minimal();
    doc["mqtt"] = block;
    EXPECT_EQ(error_of(doc), key) << block.dump();
  }
}

TEST(MqttConfig, TheSiteIdIsOneTopicLevel) {
  for (const char* bad : {"", "a/b", "a+", "#"}) {
    auto doc = minimal();
    doc["site"]["id"] = bad;
    EXPECT_EQ(error_of(doc), "/site/id") << bad;
  }
}

TEST(MqttConfig, StationIdsNameTopicLevelsWhenThereIsMqtt) {
  auto doc = minimal();
  doc["stations"][0]["id"] = "face/1";
  EXPECT_EQ(error_of(doc), "/stations/0/id");
  doc["stations"][0]["id"] = "service";
  EXPECT_EQ(error_of(doc), "/stations/0/id");
  doc.erase("mqtt");
  EXPECT_EQ(error_of(doc), "<no error>");  // without MQTT the id is no topic
}

TEST(MqttConfig, ASharedTargetsIdNamesItsFusedTopic) {
  auto doc = minimal();
  doc["stations"][0]["id"] = "target";
  EXPECT_EQ(error_of(doc), "/stations/0/id");  // the level of the fused tracks' topics
  doc["stations"][0]["id"] = "face-1";
  auto second = doc["stations"][0];
  second["id"] = "face-2";
  doc["stations"].push_back(second);
  doc["targets"][0]["id"] = "shearer/1";
  doc["stations"][0]["targets"][0] = "shearer/1";
  doc["stations"][1]["targets"][0] = "shearer/1";
  EXPECT_EQ(error_of(doc), "/targets/0/id");  // fused by two stations: {prefix}/{site}/target/{id}
  doc["fusion"] = {{"enabled", false}};
  EXPECT_EQ(error_of(doc), "<no error>");
}

TEST(MqttConfig, TheCaFileIsTakenBesideTheConfig) {
  auto doc = minimal();
  doc["mqtt"] = {{"url", "mqtts://broker"}, {"ca_file", "certs/ca.pem"}};
  auto c = parse_config(doc);
  resolve_paths(c, "/etc/gyrorts");
  EXPECT_EQ(c.mqtt->ca_file, "/etc/gyrorts/certs/ca.pem");
}

TEST(MqttMetrics, TheFiguresAppearOnlyWithAnMqttOutput) {
  const service::hub_stats hub;
  const api::health_view health;
  const api::api_counters counters;
  EXPECT_EQ(api::render_metrics(hub, health, counters, "").find("gyrorts_mqtt_"),
            std::string::npos);
  mqtt::mqtt_stats s;
  s.connected = true;
  s.published = 12;
  s.dropped = 3;
  s.queued = 4;
  s.in_flight = 5;
  s.connections = 2;
  const auto text = api::render_metrics(hub, health, counters, "", s);
  for (const char* line : {"\ngyrorts_mqtt_connected 1\n", "\ngyrorts_mqtt_published_total 12\n",
                           "\ngyrorts_mqtt_dropped_total 3\n", "\ngyrorts_mqtt_outbox_depth 4\n",
                           "\ngyrorts_mqtt_in_flight 5\n", "\ngyrorts_mqtt_connections_total 2\n",
                           "# TYPE gyrorts_mqtt_dropped_total counter\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line;
}

}  // namespace
}  // namespace gyrorts::service

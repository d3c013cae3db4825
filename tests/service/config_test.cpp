// config_test.cpp: the shipped configs load; every kind of bad value is refused naming its key.
#include "service/config/config.hpp"
#include "service/station/instrument_factory.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace gyrorts::service {
namespace {

nlohmann::json minimal() {
  return nlohmann::json::parse(R"({
    "site": {"lat": 39.5, "lon": 116.8},
    "control_points": [{"id": "BS1", "northing": 4372000.0, "easting": 482000.0, "height": -480.0}],
    "targets": [{"id": "shearer-1", "region": {"from_northing": 4372100, "from_easting": 482000,
                 "to_northing": 4372300, "to_easting": 482000}}],
    "stations": [{"id": "face-1", "approximate": {"northing": 4372050, "easting": 481990,
                  "height": -480}, "control_points": ["BS1"], "targets": ["shearer-1"]}]
  })");
}

std::string error_key(const nlohmann::json& doc) {
  try {
    parse_config(doc);
  } catch (const config_error& e) {
    return e.key();
  }
  return "<no error>";
}

TEST(Config, MinimalConfigGetsTheDocumentedDefaults) {
  const auto c = parse_config(minimal());
  ASSERT_EQ(c.stations.size(), 1u);
  const auto& s = c.stations[0];
  EXPECT_EQ(s.instrument.transport, "tcp");
  EXPECT_EQ(s.instrument.port, 7201);
  EXPECT_DOUBLE_EQ(s.gyro_sigma_arcsec, 90.0);
  EXPECT_DOUBLE_EQ(s.instrument.angle_sigma_arcsec, 0.5);
  EXPECT_DOUBLE_EQ(c.site.refraction_k, 0.13);
  EXPECT_EQ(s.setup_method, "backsight");
  EXPECT_TRUE(s.automatic);
  EXPECT_EQ(c.api.listen, "127.0.0.1:8080");
  EXPECT_FALSE(c.api.allow_anonymous_reads);
  EXPECT_EQ(c.database.batch_rows, 500u);
}

// The configuration's site block is a scene's: the same limits (see the scene test of the same
// name).
TEST(Config, TheSiteBlockHasTheScenesLimits) {
  auto doc = minimal();
  doc["site"]["earth_radius"] = 6.8e6;
  EXPECT_EQ(error_key(doc), "/site/earth_radius");
  doc = minimal();
  doc["site"]["mean_height"] = -11000.0;
  EXPECT_EQ(error_key(doc), "<no error>");
}

// Each instrument timeout has its own key, its default is the one docs/configuration.md gives, and
// it reaches the GeoCOM client's matching timeouts (and only those).
TEST(Config, EachInstrumentTimeoutHasItsKeyItsDocumentedDefaultAndItsOperation) {
  std::ifstream doc_file(std::string(GYRORTS_SOURCE_DIR) + "/docs/configuration.md");
  std::stringstream doc;
  doc << doc_file.rdbuf();
  const auto defaults = parse_config(minimal()).stations.at(0).instrument.timeouts;
  ASSERT_EQ(instrument_timeout_keys().size(), 6u);
  for (const auto& t : instrument_timeout_keys()) {
    const std::regex row("\\| `instrument\\." + std::string(t.key) + "` \\| `([0-9]+)` \\|");
    std::smatch m;
    const std::string text = doc.str();
    ASSERT_TRUE(std::regex_search(text, m, row)) << t.key << " is not in docs/configuration.md";
    EXPECT_EQ((defaults.*t.field).count(), std::stoll(m[1].str())) << t.key;
  }

  auto with = minimal();
  auto& in = with["stations"][0]["instrument"];
  in["request_timeout_ms"] = 1001;
  in["measure_timeout_ms"] = 1002;
  in["search_timeout_ms"] = 1003;
  in["power_search_timeout_ms"] = 1004;
  in["levelling_timeout_ms"] = 1005;
  in["north_seek_timeout_ms"] = 1006;
  const auto g = geocom_config_of(parse_config(with).stations.at(0)).timeout;
  using ms = std::chrono::milliseconds;
  EXPECT_EQ(g.normal, ms(1001));
  EXPECT_EQ(g.measure, ms(1002));
  EXPECT_EQ(g.search, ms(1003));
  EXPECT_EQ(g.fine_adjust, ms(1003));
  EXPECT_EQ(g.positioning, ms(1003));
  EXPECT_EQ(g.lock_in, ms(1003));
  EXPECT_EQ(g.power_search, ms(1004));
  EXPECT_EQ(g.levelling, ms(1005));
  EXPECT_EQ(g.north_seek, ms(1006));
}

TEST(Config, BadValuesNameTheirKey) {
  auto doc = minimal();
  doc["site"]["lat"] = 91.0;
  EXPECT_EQ(error_key(doc), "/site/lat");

  doc = minimal();
  doc["site"]["lat"] = "north";
  EXPECT_EQ(error_key(doc), "/site/lat");

  doc = minimal();
  doc["stations"][0]["instrument"] = {{"port", 70000}};
  EXPECT_EQ(error_key(doc), "/stations/0/instrument/port");

  doc = minimal();
  doc["stations"][0]["targets"] = {"nope"};
  EXPECT_EQ(error_key(doc), "/stations/0/targets/0");

  doc = minimal();
  doc["stations"][0]["rate_hz"] = 50;
  EXPECT_EQ(error_key(doc), "/stations/0/rate_hz");

  doc = minimal();
  doc["stations"][0]["setup_method"] = "free_station";  // needs two control points
  EXPECT_EQ(error_key(doc), "/stations/0/control_points");

  doc = minimal();
  doc["control_points"].push_back(doc["control_points"][0]);
  EXPECT_EQ(error_key(doc), "/control_points/1/id");

  doc = minimal();
  doc["stations"][0]["gyro_constnat_arcsec"] = 12.0;  // misspelt: refused, not ignored
  EXPECT_EQ(error_key(doc), "/stations/0/gyro_constnat_arcsec");

  doc = minimal();
  doc["api"] = {{"tokens", {{{"token", "x"}, {"role", "admin"}}}}};
  EXPECT_EQ(error_key(doc), "/api/tokens/0/role");

  doc = minimal();
  doc.erase("stations");
  EXPECT_EQ(error_key(doc), "/stations");
}

// stations[].resetup: the fast re-set-up by default, the two checks off; each bad value names
// its key.
TEST(Config, TheResetupBlock) {
  auto c = parse_config(minimal());
  EXPECT_EQ(c.stations[0].resetup.north_seek, "when_needed");
  EXPECT_EQ(c.stations[0].resetup.gyro_check_every_setups, 0);
  EXPECT_DOUBLE_EQ(c.stations[0].resetup.gyro_check_every_hours, 0.0);
  auto doc = minimal();
  doc["stations"][0]["resetup"] = {
      {"north_seek", "always"}, {"gyro_check_every_setups", 5}, {"gyro_check_every_hours", 8.5}};
  c = parse_config(doc);
  EXPECT_EQ(c.stations[0].resetup.north_seek, "always");
  EXPECT_EQ(c.stations[0].resetup.gyro_check_every_setups, 5);
  EXPECT_DOUBLE_EQ(c.stations[0].resetup.gyro_check_every_hours, 8.5);
  const std::vector<std::pair<nlohmann::json, std::string>> bad{
      {{{"north_seek", "sometimes"}}, "/stations/0/resetup/north_seek"},
      {{{"north_seek", 1}}, "/stations/0/resetup/north_seek"},
      {{{"gyro_check_every_setups", -1}}, "/stations/0/resetup/gyro_check_every_setups"},
      {{{"gyro_check_every_setups", 2.5}}, "/stations/0/resetup/gyro_check_every_setups"},
      {{{"gyro_check_every_hours", -0.5}}, "/stations/0/resetup/gyro_check_every_hours"},
      {{{"gyro_check_every_hours", "daily"}}, "/stations/0/resetup/gyro_check_every_hours"},
      {{{"gyro_check_every_day", 1}}, "/stations/0/resetup/gyro_check_every_day"},
  };
  for (const auto& [block, key] : bad) {
    doc = minimal();
    doc["stations"][0]["resetup"] = block;
    EXPECT_EQ(error_key(doc), key) << block.dump();
  }
  doc = minimal();
  doc["stations"][0]["resetup"] = "fast";
  EXPECT_EQ(error_key(doc), "/stations/0/resetup");
}

// The replay memory: a time span by default; the older count key alone keeps its meaning; both
// apply when both are given; a bad value names its key.
TEST(Config, TheReplayMemoryKeys) {
  auto doc = minimal();
  auto c = parse_config(doc);
  EXPECT_EQ(c.api.replay_memory, 0u);  // no count limit of its own
  EXPECT_EQ(c.api.replay_memory_seconds, std::chrono::seconds(300));
  doc["api"] = {{"replay_memory", 1024}};
  c = parse_config(doc);
  EXPECT_EQ(c.api.replay_memory, 1024u);
  EXPECT_EQ(c.api.replay_memory_seconds, std::chrono::seconds(0));  // the count alone
  doc["api"] = {{"replay_memory_seconds", 60}};
  c = parse_config(doc);
  EXPECT_EQ(c.api.replay_memory, 0u);
  EXPECT_EQ(c.api.replay_memory_seconds, std::chrono::seconds(60));
  doc["api"] = {{"replay_memory", 500}, {"replay_memory_seconds", 60}};
  c = parse_config(doc);
  EXPECT_EQ(c.api.replay_memory, 500u);
  EXPECT_EQ(c.api.replay_memory_seconds, std::chrono::seconds(60));
  for (const nlohmann::json& bad : {nlohmann::json(0), nlohmann::json(86401), nlohmann::json(-5),
                                    nlohmann::json(1.5), nlohmann::json("300")}) {
    doc["api"] = {{"replay_memory_seconds", bad}};
    EXPECT_EQ(error_key(doc), "/api/replay_memory_seconds") << bad;
  }
  doc["api"] = {{"replay_memory", 0}, {"replay_memory_seconds", 60}};
  EXPECT_EQ(error_key(doc), "/api/replay_memory");
}

// A NUL character (which PostgreSQL can store neither in text nor in jsonb) is refused in any
// string, naming its key: a control point's id, a target's name, a station's id.
TEST(Config, ANulCharacterInAStringIsRefusedNamingItsKey) {
  auto doc = minimal();
  doc["control_points"][0]["id"] = std::string("BS\0001", 4);
  EXPECT_EQ(error_key(doc), "/control_points/0/id");
  doc = minimal();
  doc["stations"][0]["id"] = std::string("face\0", 5);
  EXPECT_EQ(error_key(doc), "/stations/0/id");
  doc = minimal();
  doc["site"]["crs"] = std::string("EPSG:4548\0", 10);
  EXPECT_EQ(error_key(doc), "/site/crs");
}

TEST(Config, TheFusionBlockAndTheTargetsItFuses) {
  auto doc = minimal();
  auto c = parse_config(doc);
  EXPECT_TRUE(c.fusion.enabled);
  EXPECT_TRUE(c.shared_targets().empty());  // one station: nothing to fuse
  EXPECT_DOUBLE_EQ(c.fusion.params.reorder_window, 0.3);
  EXPECT_EQ(c.fusion.params.consistency.alert_after, 6u);
  auto second = doc["stations"][0];
  second["id"] = "face-2";
  doc["stations"].push_back(second);
  doc["fusion"] = {{"reorder_window_s", 0.5},
                   {"station_timeout_s", 3.0},
                   {"max_gap_s", 20.0},
                   {"process_noise", 0.2},
                   {"consistency",
                    {{"pair_window_s", 0.05},
                     {"chi_square", 11.34},
                     {"window", 20},
                     {"alert_after", 10},
                     {"clear_below", 3}}}};
  c = parse_config(doc);
  EXPECT_EQ(c.shared_targets(), std::vector<std::string>{"shearer-1"});
  EXPECT_DOUBLE_EQ(c.fusion.params.reorder_window, 0.5);
  EXPECT_DOUBLE_EQ(c.fusion.params.station_timeout, 3.0);
  EXPECT_DOUBLE_EQ(c.fusion.params.max_gap, 20.0);
  EXPECT_DOUBLE_EQ(c.fusion.params.process_noise, 0.2);
  EXPECT_DOUBLE_EQ(c.fusion.params.consistency.pair_window, 0.05);
  EXPECT_DOUBLE_EQ(c.fusion.params.consistency.threshold, 11.34);
  EXPECT_EQ(c.fusion.params.consistency.window, 20u);
  EXPECT_EQ(c.fusion.params.consistency.alert_after, 10u);
  EXPECT_EQ(c.fusion.params.consistency.clear_below, 3u);
  for (const auto& [key, bad] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"/fusion/reorder_window_s", -1.0},
           {"/fusion/station_timeout_s", 0.0},
           {"/fusion/enabled", "yes"},
           {"/fusion/bogus", 1},
           {"/fusion/consistency/alert_after", 30},  // more than the window
           {"/fusion/consistency/clear_below", 11},  // more than alert_after
       }) {
    auto d = doc;
    const auto last = key.rfind('/');
    const std::string name = key.substr(last + 1);
    if (key.starts_with("/fusion/consistency/"))
      d["fusion"]["consistency"][name] = bad;
    else
      d["fusion"][name] = bad;
    EXPECT_EQ(error_key(d), key) << key;
  }
}

TEST(Config, ShippedConfigsLoad) {
  for (const char* name : {"demo-face.json", "paper-2023.json"}) {
    const std::string path = std::string(GYRORTS_SOURCE_DIR) + "/config/" + name;
    const auto c = load_config(path);
    EXPECT_FALSE(c.stations.empty()) << name;
    EXPECT_EQ(c.stations[0].instrument.port, 7201) << name;
    EXPECT_TRUE(c.stations[0].automatic) << name;
  }
}

// Relative paths in a file are relative to the file's folder, the journal's default included;
// absolute ones stay as they are.
TEST(Config, RelativePathsAreTakenFromTheConfigFilesFolder) {
  namespace fs = std::filesystem;
  const fs::path folder =
      fs::temp_directory_path() / ("gyrorts-config-test-" + std::to_string(::getpid()));
  fs::create_directories(folder / "etc");
  const auto load = [&](const nlohmann::json& doc) {
    std::ofstream(folder / "etc" / "gyrorts.json") << doc.dump();
    // A relative path to the file, so the folder must be made absolute too.
    return load_config(fs::relative(folder / "etc" / "gyrorts.json").string());
  };
  auto doc = minimal();
  auto c = load(doc);
  EXPECT_EQ(c.database.journal_dir, (folder / "etc" / ".local" / "journal").string());
  EXPECT_EQ(c.api.dashboard_dir, "");  // empty: the built-in dashboard, not a folder
  doc["database"] = {{"journal_dir", "../var/journal"}};
  doc["api"] = {{"dashboard_dir", "www"}};
  c = load(doc);
  EXPECT_EQ(c.database.journal_dir, (folder / "var" / "journal").string());
  EXPECT_EQ(c.api.dashboard_dir, (folder / "etc" / "www").string());
  doc["database"] = {{"journal_dir", "/var/lib/gyrorts/journal"}};
  c = load(doc);
  EXPECT_EQ(c.database.journal_dir, "/var/lib/gyrorts/journal");
  // A document parsed without a file keeps its paths as written.
  EXPECT_EQ(parse_config(minimal()).database.journal_dir, ".local/journal");
  fs::remove_all(folder);
}

// The link trace: off by default, its size limit validated, both handed to the GeoCOM client, a
// relative path taken from the configuration file's folder, and one file per station.
TEST(Config, TheInstrumentTraceKeys) {
  const auto defaults = parse_config(minimal()).stations.at(0).instrument;
  EXPECT_EQ(defaults.trace, "");
  EXPECT_EQ(defaults.trace_max_bytes, 16u * 1024 * 1024);

  auto doc = minimal();
  doc["stations"][0]["instrument"] = {{"trace", "/var/log/gyrorts/face-1.trace"},
                                      {"trace_max_bytes", 65536}};
  const auto g = geocom_config_of(parse_config(doc).stations.at(0));
  EXPECT_EQ(g.trace, "/var/log/gyrorts/face-1.trace");
  EXPECT_EQ(g.trace_max_bytes, 65536u);
  for (const long long bad : {65535LL, (1LL << 30) + 1}) {
    doc["stations"][0]["instrument"]["trace_max_bytes"] = bad;
    EXPECT_EQ(error_key(doc), "/stations/0/instrument/trace_max_bytes") << bad;
  }
  doc["stations"][0]["instrument"]["trace_max_bytes"] = 65536;
  doc["stations"][0]["instrument"]["trace"] = 7;
  EXPECT_EQ(error_key(doc), "/stations/0/instrument/trace");

  // Two stations cannot share one trace file.
  doc = minimal();
  auto second = doc["stations"][0];
  second["id"] = "face-2";
  doc["stations"][0]["instrument"]["trace"] = "face.trace";
  second["instrument"]["trace"] = "face.trace";
  doc["stations"].push_back(second);
  EXPECT_EQ(error_key(doc), "/stations/1/instrument/trace");

  // load_config: a relative path lies next to the file, an absolute one stays.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gyrorts-config-trace-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  doc["stations"][1]["instrument"]["trace"] = "/tmp/face-2.trace";
  std::ofstream(dir / "service.json") << doc.dump();
  const auto loaded = load_config((dir / "service.json").string());
  EXPECT_EQ(loaded.stations.at(0).instrument.trace, (dir / "face.trace").string());
  EXPECT_EQ(loaded.stations.at(1).instrument.trace, "/tmp/face-2.trace");
  std::filesystem::remove_all(dir);
}

TEST(Config, UnreadableOrInvalidFileIsAConfigError) {
  EXPECT_THROW(load_config("/nonexistent/gyrorts.json"), config_error);
}

}  // namespace
}  // namespace gyrorts::service

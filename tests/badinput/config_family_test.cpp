// config_family_test.cpp: malformed service configs (`gyrorts serve --check --config F`), scenes
// (`gyrorts-sim --scene F`) and command lines: exit 2 naming the key, never a crash.
#include "tests/badinput/malformed_family.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

namespace gyrorts::badinput {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch_root(const std::string& name) {
  const auto dir =
      fs::temp_directory_path() / ("gyrorts-badinput-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

json read_commented_json(const fs::path& path) {
  return json::parse(slurp(path), nullptr, true, /*ignore_comments=*/true);
}

void report(const std::vector<std::string>& problems, std::size_t total, const std::string& what) {
  for (const auto& p : problems) ADD_FAILURE() << p;
  std::cout << what << ": " << total << " variants, " << problems.size() << " broke the rules\n";
}

// The required keys of the service configuration (docs/configuration.md: "required", the
// token's token and role, and each part of `expected` once `expected` is given).
bool config_key_required(const std::string& p) {
  static const std::set<std::string> required{
      "/site/lat",
      "/site/lon",
      "/control_points/0/id",
      "/control_points/0/northing",
      "/control_points/0/easting",
      "/control_points/0/height",
      "/targets/0/id",
      "/targets/0/region/from_northing",
      "/targets/0/region/from_easting",
      "/targets/0/region/to_northing",
      "/targets/0/region/to_easting",
      "/targets/0/expected/northing",
      "/targets/0/expected/easting",
      "/targets/0/expected/height",
      "/stations/0/id",
      "/stations/0/approximate/northing",
      "/stations/0/approximate/easting",
      "/stations/0/approximate/height",
      "/stations/0/control_points",
      "/api/tokens/0/token",
      "/api/tokens/0/role",
      "/mqtt/url",
  };
  // An object is required when a required key lives in it (and it is not itself optional as a
  // whole: `expected` and the token list may be left out).
  if (required.count(p)) return true;
  if (p == "/targets/0/expected" || p == "/api/tokens" || p == "/api" || p == "/mqtt") return false;
  // A password needs its username.
  if (p == "/mqtt/username") return true;
  for (const auto& r : required)
    if (r.rfind(p + "/", 0) == 0) return true;
  return false;
}

std::vector<json> config_out_of_range(const std::string& p, const json& v) {
  static const std::map<std::string, std::string> refused{
      {"crs", "EPSG:0"}, {"transport", "udp"},      {"parity", "mark"}, {"setup_method", "magic"},
      {"role", "admin"}, {"listen", "nowhere:80x"}, {"id", ""},         {"token", ""},
  };
  if (v.is_number_integer()) return {-1, 1.5, 1e300};
  if (v.is_number()) return {1e300, -1e300};
  if (v.is_string()) {
    if (last_key(p) == "north_seek") return {"sometimes"};
    const auto it = refused.find(last_key(p));
    if (it != refused.end()) return {it->second};
    // An element of an id list: empty, or naming nothing configured.
    if (p.find("/control_points/") != std::string::npos && p.rfind("/stations/", 0) == 0)
      return {"", "no-such-point"};
    if (p.find("/targets/") != std::string::npos && p.rfind("/stations/", 0) == 0)
      return {"", "no-such-target"};
  }
  if (v.is_array() && p == "/stations/0/control_points") return {json::array()};
  if (v.is_array() && p == "/stations") return {json::array()};
  return {};
}

fs::path full_config_path() {
  return fs::path(GYRORTS_SOURCE_DIR) / "tests/badinput/full_config.json";
}

TEST(config_family, the_full_config_sets_every_documented_key) {
  const json base = read_commented_json(full_config_path());
  std::set<std::string> keys;
  for (const auto& n : nodes_of(base))
    if (n.in_object) keys.insert(last_key(n.pointer));
  const std::string doc = slurp(fs::path(GYRORTS_SOURCE_DIR) / "docs/configuration.md");
  const auto section = doc.find("## Service configuration");
  ASSERT_NE(section, std::string::npos);
  std::istringstream lines(doc.substr(section));
  std::size_t documented = 0;
  const std::regex quoted("`([^`]+)`");
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::string first_cell = line.substr(1, line.find('|', 1) - 1);
    for (std::sregex_iterator it(first_cell.begin(), first_cell.end(), quoted), end; it != end;
         ++it) {
      std::string key = (*it)[1];
      if (key.size() > 2 && key.substr(key.size() - 2) == "[]") key.resize(key.size() - 2);
      key = key.substr(key.rfind('.') + 1);
      ++documented;
      EXPECT_TRUE(keys.count(key)) << "documented key '" << key << "' is not in full_config.json";
    }
  }
  EXPECT_GT(documented, 60u);
}

TEST(config_family, every_malformed_config_exits_2_naming_the_key) {
  const json base = read_commented_json(full_config_path());
  const auto dir = scratch_root("config");
  // The base itself is valid.
  {
    const auto file = dir / "base.json";
    std::ofstream(file) << base.dump(2);
    const auto r = run_program({GYRORTS_PATH, "serve", "--check", "--config", file}, dir / "base");
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_NE(r.out.find("configuration ok"), std::string::npos) << r.out;
  }
  family_rules rules;
  rules.removal = [](const std::string& p) {
    return config_key_required(p) ? outcome::invalid : outcome::valid;
  };
  // Without the lists, the station's references to them are what is wrong.
  rules.removal_blame = [](const std::string& p) -> std::string {
    if (p == "/control_points") return "/stations/0/control_points/0";
    if (p == "/targets") return "/stations/0/targets/0";
    if (p == "/mqtt/username") return "/mqtt/password";
    return p;
  };
  rules.out_of_range = config_out_of_range;
  auto variants = structural_variants(base, rules);
  for (auto& v : file_variants(base)) variants.push_back(std::move(v));
  std::map<std::string, int> tally;
  const auto problems = check_variants(
      variants,
      [&](const variant& v, std::size_t i, std::string& file) {
        const auto sub = dir / std::to_string(i);
        fs::create_directories(sub);
        file = (sub / "config.json").string();
        std::ofstream(file, std::ios::binary) << v.text;
        auto r = run_program({GYRORTS_PATH, "serve", "--check", "--config", file}, sub);
        fs::remove_all(sub);
        return r;
      },
      &tally);
  report(problems, variants.size(), "gyrorts serve --check");
  std::cout << "accepted " << tally["accepted"] << ", refused " << tally["refused"] << "\n";
  EXPECT_GT(variants.size(), 300u);
  fs::remove_all(dir);
}

TEST(config_family, a_missing_or_unreadable_config_exits_2) {
  const auto dir = scratch_root("config-files");
  fs::create_directories(dir / "a-directory");
  for (const std::string& path : {(dir / "does-not-exist.json").string(),
                                  (dir / "a-directory").string(), std::string("/dev/null")}) {
    const auto r = run_program({GYRORTS_PATH, "serve", "--check", "--config", path}, dir / "run");
    EXPECT_EQ(r.status, 2) << path << ": " << r.err;
    EXPECT_FALSE(r.crashed()) << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  }
  fs::remove_all(dir);
}

TEST(config_family, malformed_serve_flags_exit_2_naming_the_flag) {
  const auto dir = scratch_root("flags");
  const std::string config = full_config_path().string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{}, "--config"},
      {{"--config"}, "--config"},
      {{"--config", config, "--bogus"}, "--bogus"},
      {{"--config", config, "--threads"}, "--threads"},
      {{"--config", config, "--threads", "0"}, "--threads"},
      {{"--config", config, "--threads", "abc"}, "--threads"},
      {{"--config", config, "--threads", "65"}, "--threads"},
      {{"--config", config, "--threads", "99999999999999999999"}, "--threads"},
      {{"--config", config, "--listen", "nowhere"}, "/api/listen"},
      {{"--config", config, "--listen", "127.0.0.1:99999"}, "/api/listen"},
      {{"--config", config, "--listen", "127.0.0.1:"}, "/api/listen"},
      {{"--config", config, "--listen", ":80"}, "/api/listen"},
      {{"--config", config, "--instrument", "face-1"}, "--instrument"},
      {{"--config", config, "--instrument", "nobody=127.0.0.1:1"}, "--instrument"},
      {{"--config", config, "--instrument", "face-1=127.0.0.1:x"}, "--instrument"},
      {{"--config", config, "--instrument", "face-1=127.0.0.1:-5"}, "--instrument"},
      {{"--config", config, "--instrument", "face-1=:5"}, "--instrument"},
      {{"--config", config, "--instrument", std::string(100000, 'x')}, "--instrument"},
  };
  for (const auto& [flags, named] : cases) {
    std::vector<std::string> argv{GYRORTS_PATH, "serve", "--check"};
    argv.insert(argv.end(), flags.begin(), flags.end());
    const auto r = run_program(argv, dir);
    std::string shown;
    for (const auto& f : flags) shown += f.substr(0, 40) + " ";
    EXPECT_EQ(r.status, 2) << shown << ": " << r.err;
    EXPECT_FALSE(r.crashed()) << shown << ": " << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << shown << ": " << r.err;
  }
  // The flags that are right pass the check.
  const auto ok =
      run_program({GYRORTS_PATH, "serve", "--check", "--config", config, "--threads", "4",
                   "--listen", "127.0.0.1:0", "--instrument", "face-1=127.0.0.1:7300"},
                  dir);
  EXPECT_EQ(ok.status, 0) << ok.err;
  fs::remove_all(dir);
}

// The scene: removing a key may leave a valid scene (its default applies), so the simulator
// either starts (it prints its ports and is stopped) or exits 2 naming that key.
TEST(scene_family, every_malformed_scene_exits_2_naming_the_key_or_is_valid) {
  const auto scene_path = fs::path(GYRORTS_SOURCE_DIR) / "config/scenes/demo-face.json";
  const json base = read_commented_json(scene_path);
  const auto dir = scratch_root("scene");
  family_rules rules;
  rules.removal = [](const std::string&) {
    return outcome::either;
  };
  // A removed key may make a sibling required instead (no path: then a static position), so the
  // message must name a key of the object the key was removed from.
  rules.removal_blame = [](const std::string& p) {
    return p.substr(0, p.rfind('/'));
  };
  rules.out_of_range = [](const std::string&, const json& v) -> std::vector<json> {
    if (v.is_number()) return {1e300, -1e300};
    return {};
  };
  auto variants = structural_variants(base, rules);
  for (auto& v : file_variants(base)) {
    // A scene has no root keys of its own beyond what the family checks already.
    variants.push_back(std::move(v));
  }
  std::map<std::string, int> tally;
  const auto problems = check_variants(
      variants,
      [&](const variant& v, std::size_t i, std::string& file) {
        const auto sub = dir / std::to_string(i);
        fs::create_directories(sub);
        file = (sub / "scene.json").string();
        std::ofstream(file, std::ios::binary) << v.text;
        auto r = run_program({GYRORTS_SIM_PATH, "--scene", file, "--listen", "127.0.0.1:0",
                              "--control", "127.0.0.1:0"},
                             sub, /*ready=*/true);
        fs::remove_all(sub);
        return r;
      },
      &tally);
  report(problems, variants.size(), "gyrorts-sim --scene");
  std::cout << "started " << tally["accepted"] << ", refused " << tally["refused"] << "\n";
  EXPECT_GT(variants.size(), 250u);
  fs::remove_all(dir);
}

TEST(scene_family, malformed_simulator_flags_exit_2_naming_the_flag) {
  const auto dir = scratch_root("sim-flags");
  const std::string scene =
      (fs::path(GYRORTS_SOURCE_DIR) / "config/scenes/demo-face.json").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{}, "--scene"},
      {{"--scene"}, "--scene"},
      {{"--scene", scene}, "--listen"},
      {{"--scene", scene, "--listen", "nowhere"}, "--listen"},
      {{"--scene", scene, "--listen", "127.0.0.1:65536"}, "--listen"},
      {{"--scene", scene, "--listen", "localhost:7201"}, "--listen"},
      {{"--scene", scene, "--listen", "127.0.0.1:0", "--control", "0.0.0.0:0"}, "--control"},
      {{"--scene", scene, "--listen", "127.0.0.1:0", "--seed", "-1"}, "--seed"},
      {{"--scene", scene, "--listen", "127.0.0.1:0", "--seed", "99999999999999999999999"},
       "--seed"},
      {{"--scene", scene, "--listen", "127.0.0.1:0", "--bogus", "1"}, "--bogus"},
      {{"--scene", (dir / "none.json").string(), "--listen", "127.0.0.1:0"}, "none.json"},
      {{"--replay", (dir / "none.trace").string(), "--listen", "127.0.0.1:0"}, "none.trace"},
      {{"--replay", scene, "--listen", "127.0.0.1:0"}, "line 1: not a trace record"},
      {{"--replay", scene, "--scene", scene, "--listen", "127.0.0.1:0"}, "--replay"},
      {{"--replay", scene, "--listen", "127.0.0.1:0", "--control", "127.0.0.1:0"}, "--control"},
  };
  for (const auto& [flags, named] : cases) {
    std::vector<std::string> argv{GYRORTS_SIM_PATH};
    argv.insert(argv.end(), flags.begin(), flags.end());
    const auto r = run_program(argv, dir);
    std::string shown;
    for (const auto& f : flags) shown += f.substr(0, 60) + " ";
    EXPECT_EQ(r.status, 2) << shown << ": " << r.err;
    EXPECT_FALSE(r.crashed()) << shown << ": " << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << shown << ": " << r.err;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gyrorts::badinput

// layering_test.cpp: the project's headers are included down the layers only
// (geo <- drivers <- service <- api <- app), and only app/ composes the service with the api.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// What each top-level folder may include of the project, itself included. tools/ (gyrorts-load)
// is a client of the service: it talks to it over the network and includes none of it.
const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::map<std::string, std::set<std::string>> table{
      {"geo", {"geo"}},
      {"drivers", {"geo", "drivers"}},
      {"service", {"geo", "drivers", "service"}},
      {"api", {"geo", "drivers", "service", "api"}},
      {"app", {"geo", "drivers", "service", "api", "app"}},
      {"tools", {"geo", "drivers", "tools"}},
  };
  return table;
}

// The layering breaches of one file: "path: includes "x/y.hpp"" for each project include its
// folder may not see. `path` is relative to the repository root.
std::vector<std::string> breaches(const std::string& path, const std::string& text) {
  std::vector<std::string> out;
  const auto folder = path.substr(0, path.find('/'));
  const auto rule = allowed().find(folder);
  if (rule == allowed().end()) return out;
  static const std::regex include(R"(^\s*#\s*include\s*"([a-z_]+)/[^"]*")");
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, include)) continue;
    const std::string target = m[1];
    if (!allowed().count(target) && target != "tests") continue;  // a library's own folder name
    if (!rule->second.count(target)) out.push_back(path + ": " + line);
  }
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Layering, AnIncludeUpTheLayersIsABreach) {
  EXPECT_EQ(breaches("service/station/station.cpp", "#include \"api/server.hpp\"\n").size(), 1u);
  EXPECT_EQ(breaches("geo/polar.cpp", "  #  include \"drivers/instrument.hpp\"\n").size(), 1u);
  EXPECT_EQ(breaches("drivers/x.cpp", "#include \"app/cli/command.hpp\"\n").size(), 1u);
  EXPECT_EQ(breaches("api/x.cpp", "#include \"tests/api/memory_backend.hpp\"\n").size(), 1u);
  EXPECT_EQ(breaches("tools/load/x.cpp", "#include \"service/fix.hpp\"\n").size(), 1u);
}

TEST(Layering, AnIncludeDownTheLayersIsNot) {
  EXPECT_TRUE(breaches("api/server.cpp", "#include \"service/hub/fix_hub.hpp\"\n").empty());
  EXPECT_TRUE(breaches("app/main.cpp",
                       "#include \"api/server.hpp\"\n"
                       "#include \"service/fix.hpp\"\n")
                  .empty());
  EXPECT_TRUE(
      breaches("geo/polar.cpp", "#include \"geo/angles.hpp\"\n#include <Eigen/Dense>\n").empty());
  // A library's own headers (libpqxx's "pqxx/...") are not the project's.
  EXPECT_TRUE(breaches("service/store/x.cpp", "#include \"pqxx/pqxx\"\n").empty());
  // Tests may include anything.
  EXPECT_TRUE(breaches("tests/x.cpp", "#include \"app/cli/command.hpp\"\n").empty());
}

TEST(Layering, NoFileOfTheTreeIncludesUpTheLayers) {
  const fs::path root = GYRORTS_SOURCE_DIR;
  std::vector<std::string> found;
  std::size_t files = 0;
  std::set<std::string> folders_including_api;
  for (const auto& [folder, _] : allowed()) {
    if (!fs::is_directory(root / folder)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root / folder)) {
      const auto ext = e.path().extension();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".in")) continue;
      const auto rel = fs::relative(e.path(), root).generic_string();
      const auto text = slurp(e.path());
      ++files;
      for (auto& b : breaches(rel, text)) found.push_back(std::move(b));
      if (text.find("#include \"api/") != std::string::npos) folders_including_api.insert(folder);
    }
  }
  EXPECT_GT(files, 150u) << "the source folders were not found under " << root;
  std::string list;
  for (const auto& f : found) list += "\n  " + f;
  EXPECT_TRUE(found.empty()) << found.size() << " includes up the layers:" << list;
  // The api is built on the service; apart from the api itself, only app/ sees both.
  EXPECT_EQ(folders_including_api, (std::set<std::string>{"api", "app"}));
}

}  // namespace

// dockerfile_packages_test.cpp: the Dockerfile's build stage installs what scripts/bootstrap
// installs.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Whitespace-separated words, without a trailing comment, quotes and line continuations.
void add_words(const std::string& text, std::set<std::string>& out) {
  std::istringstream in(text.substr(0, text.find('#')));
  for (std::string w; in >> w;) {
    w.erase(std::remove_if(w.begin(), w.end(), [](char c) { return c == '"' || c == '\\'; }),
            w.end());
    if (!w.empty()) out.insert(w);
  }
}

// The words of scripts/bootstrap's `packages=( ... )`.
std::set<std::string> bootstrap_packages(const std::string& script) {
  std::set<std::string> out;
  bool inside = false;
  for (const auto& line : lines_of(script)) {
    if (!inside && line.rfind("packages=(", 0) == 0) {
      inside = true;
      add_words(line.substr(10), out);
      continue;
    }
    if (!inside) continue;
    if (line.find(')') != std::string::npos) {
      add_words(line.substr(0, line.find(')')), out);
      break;
    }
    add_words(line, out);
  }
  return out;
}

// The words of the Dockerfile's `ARG BUILD_PACKAGES="..."` (continued with backslashes).
std::set<std::string> dockerfile_packages(const std::string& dockerfile) {
  std::set<std::string> out;
  const auto lines = lines_of(dockerfile);
  const std::string key = "ARG BUILD_PACKAGES=";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind(key, 0) != 0) continue;
    add_words(lines[i].substr(key.size()), out);
    while (!lines[i].empty() && lines[i].back() == '\\' && i + 1 < lines.size())
      add_words(lines[++i], out);
    break;
  }
  return out;
}

// The Dockerfile's `# host-only packages: ...` line: bootstrap's packages left out on purpose.
std::set<std::string> host_only_packages(const std::string& dockerfile) {
  std::set<std::string> out;
  const std::string key = "# host-only packages:";
  for (const auto& line : lines_of(dockerfile))
    if (line.rfind(key, 0) == 0) {
      std::istringstream in(line.substr(key.size()));
      for (std::string w; in >> w;) out.insert(w);
    }
  return out;
}

std::string joined(const std::set<std::string>& s) {
  std::string out;
  for (const auto& w : s) out += (out.empty() ? "" : " ") + w;
  return out;
}

const std::string source_dir = GYRORTS_SOURCE_DIR;

TEST(DockerfilePackages, BuildStageInstallsWhatBootstrapInstalls) {
  const auto bootstrap = bootstrap_packages(read_file(source_dir + "/scripts/bootstrap"));
  const auto dockerfile_text = read_file(source_dir + "/docker/Dockerfile");
  const auto image = dockerfile_packages(dockerfile_text);
  const auto host_only = host_only_packages(dockerfile_text);
  // The parsers found the lists (a renamed variable must not make the test pass vacuously).
  ASSERT_GE(bootstrap.size(), 20u);
  ASSERT_GE(image.size(), 20u);
  ASSERT_TRUE(image.count("libpqxx-dev")) << joined(image);

  std::set<std::string> missing, extra, stale_exclusion, both;
  for (const auto& p : bootstrap)
    if (!image.count(p) && !host_only.count(p)) missing.insert(p);
  for (const auto& p : image)
    if (!bootstrap.count(p)) extra.insert(p);
  for (const auto& p : host_only) {
    if (!bootstrap.count(p)) stale_exclusion.insert(p);
    if (image.count(p)) both.insert(p);
  }
  EXPECT_TRUE(missing.empty()) << "installed by scripts/bootstrap, not by the Dockerfile: "
                               << joined(missing);
  EXPECT_TRUE(extra.empty()) << "installed by the Dockerfile, not by scripts/bootstrap: "
                             << joined(extra);
  EXPECT_TRUE(stale_exclusion.empty())
      << "host-only packages that scripts/bootstrap no longer installs: "
      << joined(stale_exclusion);
  EXPECT_TRUE(both.empty()) << "host-only and in the image: " << joined(both);
}

TEST(DockerfilePackages, ParsersReadContinuationsAndComments) {
  const auto b = bootstrap_packages("x\npackages=(\n  a b # c\n  d\n)\ne f\n");
  EXPECT_EQ(b, (std::set<std::string>{"a", "b", "d"}));
  const auto d = dockerfile_packages("FROM x\nARG BUILD_PACKAGES=\"a b \\\n  c \\\n  d\"\nRUN e\n");
  EXPECT_EQ(d, (std::set<std::string>{"a", "b", "c", "d"}));
  EXPECT_EQ(host_only_packages("# host-only packages: p q\n"), (std::set<std::string>{"p", "q"}));
}

}  // namespace

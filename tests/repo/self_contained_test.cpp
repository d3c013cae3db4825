// self_contained_test.cpp: no tracked file refers to anything outside the repository.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

// What a clone alone in an empty folder does not have: the folder beside the repository that the
// team reads. Built from pieces so that this file does not itself match.
const std::vector<std::string>& outside_references() {
  static const std::vector<std::string> needles{std::string("..") + "/" + "shared",
                                                std::string("METHOD") + ".md"};
  return needles;
}

// The files of `root` (relative paths) whose text contains one of `needles`, as "path: needle".
std::vector<std::string> files_mentioning(const std::filesystem::path& root,
                                          const std::vector<std::string>& files,
                                          const std::vector<std::string>& needles) {
  std::vector<std::string> found;
  for (const auto& f : files) {
    std::ifstream in(root / f, std::ios::binary);
    if (!in) continue;  // a tracked file deleted in the work tree
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    for (const auto& n : needles)
      if (text.find(n) != std::string::npos) found.push_back(f + ": " + n);
  }
  return found;
}

// `git ls-files` of the source tree; empty when git or the repository is not there.
std::vector<std::string> tracked_files(const std::filesystem::path& root) {
  const std::string command = "git -C '" + root.string() + "' ls-files -z 2>/dev/null";
  std::vector<std::string> files;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return files;
  std::string name;
  for (int c = std::fgetc(pipe); c != EOF; c = std::fgetc(pipe)) {
    if (c == '\0') {
      files.push_back(name);
      name.clear();
    } else {
      name.push_back(static_cast<char>(c));
    }
  }
  pclose(pipe);
  return files;
}

TEST(Repository, NoTrackedFileRefersOutsideIt) {
  const std::filesystem::path root = GYRORTS_SOURCE_DIR;
  const auto files = tracked_files(root);
  ASSERT_GT(files.size(), 100u) << "git ls-files found no tracked files under " << root;
  const auto found = files_mentioning(root, files, outside_references());
  std::string list;
  for (const auto& f : found) list += "\n  " + f;
  EXPECT_TRUE(found.empty()) << "tracked files that refer outside the repository:" << list;
}

// The scan does find a reference: a planted file in a scratch tree is reported, a clean one not.
TEST(Repository, ScanFindsAPlantedReference) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("gyrorts-repo-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir / "docs");
  std::ofstream(dir / "docs" / "bad.md") << "see " << outside_references()[0] << "/data/x.csv\n";
  std::ofstream(dir / "docs" / "good.md") << "see docs/method.md\n";
  const auto found = files_mentioning(dir, {"docs/bad.md", "docs/good.md"}, outside_references());
  std::filesystem::remove_all(dir);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0], "docs/bad.md: " + outside_references()[0]);
}

}  // namespace

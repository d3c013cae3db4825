// start_rule_test.cpp: which list a start serves: the first start stores the file's, a stored
// edit wins with a warning naming what differs, --site-from-config takes the file's.
#include "service/records/start_rule.hpp"

#include <gtest/gtest.h>

namespace gyrorts::service::records {
namespace {

using nlohmann::json;

const json file_list = json::array({{{"id", "K1"}, {"northing", 100.0}, {"easting", 200.0}},
                                    {{"id", "K2"}, {"northing", 110.0}, {"easting", 210.0}}});
const std::vector<std::pair<std::string, std::string>> used = {{"face-1", "K1"}, {"face-1", "K2"}};

stored_list edited() {
  json list = file_list;
  list[0]["northing"] = 100.25;
  return {list, 4, "surveyor Li", "2024-05-01T08:30:00.000000Z"};
}

TEST(StartRule, WithNothingStoredTheFileIsServedAndStoredAsTheFirstVersion) {
  const auto c = choose_start_list("control points", file_list, std::nullopt, false, used);
  EXPECT_EQ(c.source, start_source::file);
  EXPECT_TRUE(c.store_file_version);
  EXPECT_EQ(c.warning, "");
  EXPECT_EQ(c.error, "");
}

TEST(StartRule, AStoredVersionEqualToTheFileNeedsNothing) {
  const stored_list same{file_list, 2, "config", "2024-05-01T08:30:00.000000Z"};
  for (const bool from_config : {false, true}) {
    const auto c = choose_start_list("control points", file_list, same, from_config, used);
    EXPECT_EQ(c.source, start_source::file);
    EXPECT_FALSE(c.store_file_version);
    EXPECT_EQ(c.warning, "");
  }
}

TEST(StartRule, AStoredEditWinsWithAWarningNamingWhatDiffers) {
  const auto c = choose_start_list("control points", file_list, edited(), false, used);
  EXPECT_EQ(c.source, start_source::stored);
  EXPECT_FALSE(c.store_file_version);
  EXPECT_EQ(c.error, "");
  EXPECT_EQ(c.warning,
            "serving the stored control points (version 4, by surveyor Li at "
            "2024-05-01T08:30:00.000000Z), not the file's, which differs: K1: northing changed "
            "(serve --site-from-config takes the file's)");
}

TEST(StartRule, SiteFromConfigTakesTheFileAndStoresItAsANewVersion) {
  const auto c = choose_start_list("control points", file_list, edited(), true, used);
  EXPECT_EQ(c.source, start_source::file);
  EXPECT_TRUE(c.store_file_version);
  ASSERT_EQ(c.changes.changed.size(), 1u);
  EXPECT_EQ(c.changes.changed[0].first, "K1");
  EXPECT_NE(c.warning.find("taking the file's control points (--site-from-config)"),
            std::string::npos)
      << c.warning;
  EXPECT_NE(c.warning.find("K1: northing changed"), std::string::npos) << c.warning;
}

TEST(StartRule, AStoredListWithoutAnIdAStationUsesIsAnErrorNamingBoth) {
  stored_list without{json::array({file_list[0]}), 3, "surveyor Li", "t"};
  const auto c = choose_start_list("control points", file_list, without, false, used);
  EXPECT_NE(c.error.find("\"K2\", which station face-1 uses"), std::string::npos) << c.error;
  EXPECT_NE(c.error.find("--site-from-config"), std::string::npos) << c.error;
  // The file's list has it: --site-from-config starts.
  EXPECT_EQ(choose_start_list("control points", file_list, without, true, used).error, "");
}

}  // namespace
}  // namespace gyrorts::service::records

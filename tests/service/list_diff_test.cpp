// list_diff_test.cpp: what changed between two versions of a list, by id and key.
#include "service/records/list_diff.hpp"

#include <gtest/gtest.h>

namespace gyrorts::service::records {
namespace {

using nlohmann::json;

const json k1 = {{"id", "K1"}, {"northing", 100.0}, {"easting", 200.0}, {"height", -5.0}};
const json k2 = {{"id", "K2"}, {"northing", 110.0}, {"easting", 210.0}, {"height", -6.0}};
const json k3 = {{"id", "K3"}, {"northing", 120.0}, {"easting", 220.0}, {"height", -7.0}};

TEST(ListDiff, TheSameListIsNoChangeAndIntegersEqualTheirDoubles) {
  json as_integers = {{"id", "K1"}, {"northing", 100}, {"easting", 200}, {"height", -5}};
  const auto d = diff_lists(json::array({k1, k2}), json::array({as_integers, k2}));
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(describe(d), "no change");
}

TEST(ListDiff, NamesAddedRemovedAndTheChangedKeysOfEachId) {
  json moved = k1;
  moved["northing"] = 100.012;
  moved["easting"] = 199.995;
  const auto d = diff_lists(json::array({k1, k2}), json::array({moved, k3}));
  EXPECT_EQ(d.added, std::vector<std::string>{"K3"});
  EXPECT_EQ(d.removed, std::vector<std::string>{"K2"});
  ASSERT_EQ(d.changed.size(), 1u);
  EXPECT_EQ(d.changed[0].first, "K1");
  EXPECT_EQ(d.changed[0].second, (std::vector<std::string>{"easting", "northing"}));
  EXPECT_FALSE(d.reordered);
  EXPECT_EQ(describe(d), "K3 added; K2 removed; K1: easting, northing changed");
  EXPECT_EQ(to_json(d), json::parse(R"({"added":["K3"],"removed":["K2"],
      "changed":[{"id":"K1","fields":["easting","northing"]}],"reordered":false})"));
}

TEST(ListDiff, AKeyPresentOnOneSideOnlyIsChangedAndNestedObjectsCompareWhole) {
  json with_sigma = k1;
  with_sigma["sigma"] = {{"northing", 0.001}};
  json other_sigma = k1;
  other_sigma["sigma"] = {{"northing", 0.002}};
  auto d = diff_lists(json::array({k1}), json::array({with_sigma}));
  ASSERT_EQ(d.changed.size(), 1u);
  EXPECT_EQ(d.changed[0].second, std::vector<std::string>{"sigma"});
  d = diff_lists(json::array({with_sigma}), json::array({other_sigma}));
  ASSERT_EQ(d.changed.size(), 1u);
  EXPECT_EQ(d.changed[0].second, std::vector<std::string>{"sigma"});
}

TEST(ListDiff, TheSameItemsInAnotherOrderAreReordered) {
  const auto d = diff_lists(json::array({k1, k2, k3}), json::array({k3, k1, k2}));
  EXPECT_TRUE(d.added.empty());
  EXPECT_TRUE(d.removed.empty());
  EXPECT_TRUE(d.changed.empty());
  EXPECT_TRUE(d.reordered);
  EXPECT_FALSE(d.empty());
  EXPECT_EQ(describe(d), "order changed");
}

TEST(ListDiff, FromNothingEveryItemIsAdded) {
  const auto d = diff_lists(json::array(), json::array({k1, k2}));
  EXPECT_EQ(d.added, (std::vector<std::string>{"K1", "K2"}));
  EXPECT_FALSE(d.reordered);
}

}  // namespace
}  // namespace gyrorts::service::records

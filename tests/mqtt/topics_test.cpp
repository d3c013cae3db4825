// topics_test.cpp: the topic names of a site, the level and prefix rules, a state's status.
#include "service/mqtt/topics.hpp"

#include <gtest/gtest.h>

namespace gyrorts::service::mqtt {
namespace {

TEST(Topics, TheNamesOfTheDocumentedTable) {
  const topic_names t("gyrorts", "longwall-8");
  EXPECT_EQ(t.fix("face-1"), "gyrorts/longwall-8/face-1/fix");
  EXPECT_EQ(t.state("face-1"), "gyrorts/longwall-8/face-1/state");
  EXPECT_EQ(t.status("face-1"), "gyrorts/longwall-8/face-1/status");
  EXPECT_EQ(t.service_status(), "gyrorts/longwall-8/service/status");
  EXPECT_EQ(t.target("shearer-1"), "gyrorts/longwall-8/target/shearer-1");
  EXPECT_EQ(t.site_filter(), "gyrorts/longwall-8/#");
}

TEST(Topics, APrefixMayHaveSeveralLevels) {
  const topic_names t("mine/north/gyrorts", "site");
  EXPECT_EQ(t.fix("a"), "mine/north/gyrorts/site/a/fix");
  EXPECT_EQ(topic_prefix_problem("mine/north/gyrorts"), "");
}

TEST(Topics, LevelsRefuseSeparatorsWildcardsAndControlCharacters) {
  EXPECT_EQ(topic_level_problem("face-1"), "");
  EXPECT_EQ(topic_level_problem("Face 1 (north)"), "");
  for (const std::string& bad :
       {std::string(), std::string("a/b"), std::string("a+"), std::string("#"), std::string("a\nb"),
        std::string(1, '\0'), std::string(257, 'x')})
    EXPECT_NE(topic_level_problem(bad), "") << bad;
}

TEST(Topics, PrefixesRefuseEmptyLevelsAndWildcards) {
  for (const char* bad : {"", "/gyrorts", "gyrorts/", "a//b", "a/+/b", "a/#"})
    EXPECT_NE(topic_prefix_problem(bad), "") << bad;
}

TEST(Topics, AStationIsOfflineOnlyWithoutItsInstrument) {
  EXPECT_EQ(status_of_state("disconnected"), "offline");
  EXPECT_EQ(status_of_state("idle"), "online");
  EXPECT_EQ(status_of_state("tracking"), "online");
  EXPECT_EQ(status_of_state("alert"), "online");
}

}  // namespace
}  // namespace gyrorts::service::mqtt

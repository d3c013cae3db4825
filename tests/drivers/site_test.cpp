// site_test.cpp: the one site reader: its defaults, its limits at and beyond each bound, its keys.
#include "drivers/json/site.hpp"
#include "drivers/json/field_reader.hpp"

#include <gtest/gtest.h>

#include <string>

namespace gyrorts::drivers {
namespace {

site_config read(const nlohmann::json& block) {
  return read_site(field_reader(block, "/site"));
}

std::string refused_key(const nlohmann::json& block) {
  try {
    (void)read(block);
  } catch (const field_error& e) {
    return e.key();
  }
  return "(accepted)";
}

TEST(SiteBlock, DefaultsAreTheDocumentedOnes) {
  const auto s = read({{"lat", 39.5}, {"lon", 116.8}});
  EXPECT_EQ(s.crs, "");
  EXPECT_DOUBLE_EQ(s.lat_deg, 39.5);
  EXPECT_DOUBLE_EQ(s.lon_deg, 116.8);
  EXPECT_DOUBLE_EQ(s.mean_height, 0.0);
  EXPECT_DOUBLE_EQ(s.refraction_k, 0.13);
  EXPECT_DOUBLE_EQ(s.earth_radius, 6371000.0);
}

TEST(SiteBlock, EachLimitHoldsAtItsBoundAndRefusesBeyondIt) {
  struct bound {
    const char* key;
    double at, beyond;
  };
  // The limits of docs/configuration.md, "site".
  const bound bounds[] = {{"lat", 90.0, 90.001},
                          {"lat", -90.0, -90.001},
                          {"lon", 180.0, 180.001},
                          {"lon", -180.0, -180.001},
                          {"mean_height", 9000.0, 9000.5},
                          {"mean_height", -12000.0, -12000.5},
                          {"refraction_k", 2.0, 2.01},
                          {"refraction_k", -2.0, -2.01},
                          {"earth_radius", 6.5e6, 6.5e6 + 1.0},
                          {"earth_radius", 6.0e6, 6.0e6 - 1.0}};
  for (const auto& b : bounds) {
    nlohmann::json block = {{"lat", 39.5}, {"lon", 116.8}};
    block[b.key] = b.at;
    EXPECT_EQ(refused_key(block), "(accepted)") << b.key << " = " << b.at;
    block[b.key] = b.beyond;
    EXPECT_EQ(refused_key(block), std::string("/site/") + b.key) << b.key << " = " << b.beyond;
  }
}

TEST(SiteBlock, MissingTypedWrongAndUnknownKeysAreRefusedByName) {
  EXPECT_EQ(refused_key({{"lon", 116.8}}), "/site/lat");
  EXPECT_EQ(refused_key({{"lat", "39.5"}, {"lon", 116.8}}), "/site/lat");
  EXPECT_EQ(refused_key({{"lat", 39.5}, {"lon", 116.8}, {"crs", 4548}}), "/site/crs");
  EXPECT_EQ(refused_key({{"lat", 39.5}, {"lon", 116.8}, {"earth_radius_m", 6.4e6}}),
            "/site/earth_radius_m");
  try {
    (void)read(nlohmann::json::array());
    ADD_FAILURE() << "an array was taken for a site block";
  } catch (const field_error& e) {
    EXPECT_EQ(e.key(), "/site");
    EXPECT_NE(std::string(e.what()).find("must be an object"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gyrorts::drivers

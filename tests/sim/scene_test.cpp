// scene_test.cpp: the scene loader: the shipped scenes load, errors name the key, the paper scene
// holds the paper's distances.
#include "drivers/sim/scene.hpp"
#include "drivers/sim/scene_error.hpp"
#include "sim_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace gyrorts::sim {
namespace {

std::string error_key(const nlohmann::json& document) {
  try {
    (void)parse_scene(document);
  } catch (const scene_error& e) {
    return e.key();
  }
  return "(no error)";
}

TEST(Scene, ShippedScenesLoad) {
  const auto demo = load_scene(test::shipped_scene("demo-face.json"));
  EXPECT_EQ(demo.station.id, "face-1");
  ASSERT_EQ(demo.targets.size(), 1u);
  EXPECT_EQ(demo.targets[0].id, "shearer-1");
  ASSERT_TRUE(demo.targets[0].path);
  EXPECT_DOUBLE_EQ(demo.targets[0].path->speed, 0.15);
  EXPECT_EQ(demo.control_points.size(), 1u);
  EXPECT_EQ(demo.occlusions.size(), 1u);

  const auto paper = load_scene(test::shipped_scene("paper-2023.json"));
  EXPECT_EQ(paper.station.id, "rts-1");
  EXPECT_DOUBLE_EQ(paper.rts.max_rate_hz, 3.0);
  EXPECT_NEAR(geo::rad_to_arcsec(paper.rts.angle_sigma), 0.5, 1e-12);
  EXPECT_NEAR(paper.rts.distance_sigma_a, 0.0006, 1e-15);
  EXPECT_NEAR(paper.rts.distance_sigma_ppm, 1.0, 1e-15);
  EXPECT_NEAR(paper.rts.coordinate_resolution, 0.001, 1e-15);
  EXPECT_NEAR(geo::rad_to_arcsec(paper.gyro.reported_sigma), 90.0, 1e-9);
  EXPECT_NEAR(geo::rad_to_arcsec(paper.gyro.true_constant - paper.gyro.nominal_constant), 45.0,
              1e-9);
}

TEST(Scene, DemoFaceIsTwoHundredMetresInTheRightZone) {
  const auto demo = load_scene(test::shipped_scene("demo-face.json"));
  const auto& p = demo.targets[0].path->points;
  double length = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    length += std::hypot(p[i].northing - p[i - 1].northing, p[i].easting - p[i - 1].easting);
  }
  EXPECT_NEAR(length, 196.0, 0.5);  // the shearer's travel between the two ends of the face
  EXPECT_EQ(geo::crs::zone_central_meridian_deg(demo.site.lon_deg), 117.0);
  const auto crs = geo::crs::from_definition(demo.site.crs);
  EXPECT_EQ(crs.epsg(), 4548);
  const auto ll = crs.inverse(demo.station.position.northing, demo.station.position.easting);
  EXPECT_NEAR(ll.lat_deg, 39.5, 0.01);
  EXPECT_NEAR(ll.lon_deg, 116.8, 0.01);
}

// The paper's distances from BS1 (paper-tables.csv, column 2) are the targets' grid distances.
TEST(Scene, PaperTargetsAreAtThePapersDistancesFromBs1) {
  std::ifstream csv(std::string(GYRORTS_TEST_DATA_DIR) + "/paper-tables.csv");
  ASSERT_TRUE(csv) << "paper-tables.csv";
  std::map<std::string, double> distance;
  for (std::string line; std::getline(csv, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("target", 0) == 0) continue;
    std::stringstream fields(line);
    std::string id, d;
    std::getline(fields, id, ',');
    std::getline(fields, d, ',');
    distance[id] = std::stod(d);
  }
  ASSERT_EQ(distance.size(), 4u);
  const auto paper = load_scene(test::shipped_scene("paper-2023.json"));
  const geo::grid_point* bs1 = nullptr;
  for (const auto& cp : paper.control_points) {
    if (cp.id == "BS1") bs1 = &*cp.position;
  }
  ASSERT_NE(bs1, nullptr);
  for (const auto& t : paper.targets) {
    ASSERT_TRUE(distance.contains(t.id)) << t.id;
    const double d =
        std::hypot(t.position->northing - bs1->northing, t.position->easting - bs1->easting,
                   t.position->height - bs1->height);
    EXPECT_NEAR(d, distance[t.id], 0.0005) << t.id;
  }
}

// A scene's site block is the configuration's: the same limits (an Earth radius of 6 800 km is
// refused by both, a face 11 km below the ellipsoid accepted by both).
TEST(Scene, TheSiteBlockHasTheConfigurationsLimits) {
  auto doc = test::base_scene();
  doc["site"]["earth_radius"] = 6.8e6;
  EXPECT_EQ(error_key(doc), "/site/earth_radius");
  doc = test::base_scene();
  doc["site"]["mean_height"] = -11000.0;
  EXPECT_EQ(error_key(doc), "(no error)");
}

TEST(Scene, ErrorsNameTheKey) {
  auto doc = test::base_scene();
  doc["station"].erase("id");
  EXPECT_EQ(error_key(doc), "/station/id");

  doc = test::base_scene();
  doc["rts"]["angle_sigma_arcsec"] = "half";
  EXPECT_EQ(error_key(doc), "/rts/angle_sigma_arcsec");

  doc = test::base_scene();
  doc["rts"]["angle_sigma_arcsec"] = -1;
  EXPECT_EQ(error_key(doc), "/rts/angle_sigma_arcsec");

  doc = test::base_scene();
  doc["gyro"]["run_sigma"] = 3;  // the unit suffix is missing: an unknown key
  EXPECT_EQ(error_key(doc), "/gyro/run_sigma");

  doc = test::base_scene();
  doc["targets"][2]["path"]["points"].erase(1);
  EXPECT_EQ(error_key(doc), "/targets/2/path/points");

  doc = test::base_scene();
  doc["targets"][1]["id"] = "T1";
  EXPECT_EQ(error_key(doc), "/targets/1/id");

  doc = test::base_scene();
  doc["targets"][0]["path"] = doc["targets"][2]["path"];
  EXPECT_EQ(error_key(doc), "/targets/0/path");

  doc = test::base_scene();
  doc["site"].erase("lat");
  EXPECT_EQ(error_key(doc), "/site/lat");

  doc = test::base_scene();
  doc["occlusions"][0]["radius_m"] = nullptr;
  EXPECT_EQ(error_key(doc), "/occlusions/0/radius_m");

  doc = test::base_scene();
  doc["targets"] = nlohmann::json::array();
  EXPECT_EQ(error_key(doc), "/targets");

  EXPECT_EQ(error_key(nlohmann::json::array()), "/");
}

TEST(Scene, UnitsAreConverted) {
  const auto s = test::base();
  EXPECT_NEAR(s.gyro.true_constant, geo::arcsec_to_rad(100.0), 1e-15);
  EXPECT_NEAR(s.rts.angle_resolution, geo::gon_to_rad(0.0001), 1e-18);
  EXPECT_NEAR(s.rts.latency, 0.020, 1e-15);
  EXPECT_NEAR(s.rts.tracking_skew, 0.015, 1e-15);
  EXPECT_NEAR(s.station.orientation, geo::deg_to_rad(10.0), 1e-15);
  EXPECT_NEAR(s.atr.fov, geo::deg_to_rad(0.25), 1e-15);
  EXPECT_NEAR(s.targets[1].prism_constant, 0.0175, 1e-15);
}

TEST(Scene, RuntimeSections) {
  EXPECT_TRUE(is_runtime_section("rts"));
  EXPECT_TRUE(is_runtime_section("occlusions"));
  EXPECT_FALSE(is_runtime_section("station"));
  EXPECT_FALSE(is_runtime_section("targets"));
  EXPECT_FALSE(is_runtime_section("seed"));
}

TEST(Scene, UnreadableFileIsAnError) {
  EXPECT_THROW((void)load_scene("/nonexistent/scene.json"), scene_error);
}

}  // namespace
}  // namespace gyrorts::sim

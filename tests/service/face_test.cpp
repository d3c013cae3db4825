// face_test.cpp: moved corridors and the advance and creep between two set-ups, by hand.
#include "service/station/face.hpp"
#include "service/station/station.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gyrorts::service {
namespace {

TEST(Face, CorridorMovesByTheStationsDisplacement) {
  corridor_anchor a;
  a.reference = {100.0, 200.0, 300.0, 200.0, 3.0, -10.0, 10.0, "station"};
  a.northing = 50.0;
  a.easting = 60.0;
  const auto r = moved_region(a, 49.5, 60.8);
  EXPECT_DOUBLE_EQ(r.from_northing, 99.5);
  EXPECT_DOUBLE_EQ(r.to_northing, 299.5);
  EXPECT_DOUBLE_EQ(r.from_easting, 200.8);
  EXPECT_DOUBLE_EQ(r.to_easting, 200.8);
  EXPECT_EQ(r.half_width, 3.0);
  EXPECT_TRUE(same_region(a.reference, a.reference));
  EXPECT_FALSE(same_region(a.reference, r));
}

TEST(Face, AdvanceAcrossAndCreepAlongTheFaceLine) {
  // Face line due north (azimuth 0): across it, to its right, is east.
  setup_record from, to;
  from.id = 7;
  from.northing = 10.0;
  from.easting = 20.0;
  to.northing = 10.3;         // 0.3 m along the face
  to.easting = 20.8;          // 0.8 m advance
  from.covariance[0] = 4e-6;  // sigma N 2 mm
  from.covariance[5] = 1e-6;  // sigma E 1 mm
  to.covariance[0] = 5e-6;
  to.covariance[5] = 8e-6;
  const auto a = split_displacement(from, to, 0.0, true);
  EXPECT_NEAR(a.advance, 0.8, 1e-12);
  EXPECT_NEAR(a.creep, 0.3, 1e-12);
  EXPECT_NEAR(a.sigma_advance, 3e-3, 1e-12);  // sqrt(1e-6 + 8e-6)
  EXPECT_NEAR(a.sigma_creep, 3e-3, 1e-12);    // sqrt(4e-6 + 5e-6)
  EXPECT_EQ(a.previous_setup, 7);
  // The demo face: line azimuth 30 deg, advance 0.865 m at 120 deg: all advance, no creep.
  const double pi = std::acos(-1.0);
  to.northing = from.northing + 0.865 * std::cos(120.0 * pi / 180.0);
  to.easting = from.easting + 0.865 * std::sin(120.0 * pi / 180.0);
  const auto b = split_displacement(from, to, 30.0 * pi / 180.0, true);
  EXPECT_NEAR(b.advance, 0.865, 1e-12);
  EXPECT_NEAR(b.creep, 0.0, 1e-12);
}

TEST(Face, FiguresAndAnchorsRoundTripThroughTheSetupsJson) {
  setup_record s;
  advance_figures a;
  a.previous_setup = 3;
  a.moved = true;
  a.advance = 0.81;
  a.creep = -0.02;
  a.sigma_advance = 0.002;
  std::map<std::string, corridor_anchor> anchors;
  const target_region r{1.0, 2.0, 3.0, 4.0, 5.0, -6.0, 7.0, "station"};
  anchors["shearer-1"] = {r, 8.0, 9.0, r};
  s.face_json =
      nlohmann::json{{"advance", advance_to_json(a)}, {"corridors", anchors_to_json(anchors)}}
          .dump();
  const auto back = advance_of(s);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->previous_setup, 3);
  EXPECT_TRUE(back->moved);
  EXPECT_DOUBLE_EQ(back->advance, 0.81);
  EXPECT_DOUBLE_EQ(back->creep, -0.02);
  const auto got = anchors_of(s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(same_region(got.at("shearer-1").reference, anchors["shearer-1"].reference));
  EXPECT_EQ(got.at("shearer-1").easting, 9.0);
  EXPECT_FALSE(advance_of(setup_record{}));
}

TEST(Face, APutsCorridorIsStoredAgainAsALaterRevision) {
  const target_region configured{1.0, 2.0, 3.0, 4.0, 5.0, -6.0, 7.0, "station"};
  const target_region given{1.5, 2.5, 3.5, 4.5, 5.0, -6.0, 7.0, "station"};
  std::map<std::string, corridor_anchor> anchors;
  anchors["shearer-1"] = {given, 8.0, 9.0, configured};
  setup_record s;
  s.face_json = R"({"advance": {"advance": 0.8}})";
  EXPECT_EQ(face_revision(s), 0);
  s.face_json = with_corridors(s.face_json, anchors);
  EXPECT_EQ(face_revision(s), 1);
  ASSERT_TRUE(advance_of(s));
  EXPECT_DOUBLE_EQ(advance_of(s)->advance, 0.8);  // the set-up's advance is kept
  setup_record again = s;
  again.face_json = with_corridors(s.face_json, anchors);
  EXPECT_EQ(face_revision(again), 2);
}

}  // namespace
}  // namespace gyrorts::service

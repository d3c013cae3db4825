// node_manager_test.cpp: replacing the shared control points and targets keeps every id a station
// uses, or changes nothing.
#include "service/station/node_manager.hpp"
#include "service/station/instrument_factory.hpp"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

namespace gyrorts::service {
namespace {

// The demo configuration's stations, instruments made but never connected (nothing is started).
struct demo_nodes {
  boost::asio::io_context io;
  service_config config = load_config(std::string(GYRORTS_SOURCE_DIR) + "/config/demo-face.json");
  node_manager nodes{io.get_executor(), config, make_geocom_instrument, result_sinks{}};
};

TEST(NodeManager, AControlPointListWithoutOneAStationUsesIsRefusedAndChangesNothing) {
  demo_nodes d;
  const auto& station = d.config.stations.at(0);
  ASSERT_FALSE(station.control_points.empty());
  const auto before = d.nodes.items()->control_points.size();
  std::vector<control_point_config> without;
  for (const auto& cp : d.config.control_points)
    if (cp.id != station.control_points.front()) without.push_back(cp);
  ASSERT_LT(without.size(), before);

  const auto refused = d.nodes.replace_control_points(without);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, make_error_code(errc::invalid_value));
  EXPECT_NE(refused.error().message.find('"' + station.control_points.front() + '"'),
            std::string::npos)
      << refused.error().message;
  EXPECT_NE(refused.error().message.find(station.id), std::string::npos) << refused.error().message;
  EXPECT_EQ(d.nodes.items()->control_points.size(), before);

  // With every used id (one coordinate changed), the list is the new catalogue.
  auto edited = d.config.control_points;
  edited.front().northing += 0.125;
  ASSERT_TRUE(d.nodes.replace_control_points(edited));
  EXPECT_EQ(d.nodes.items()->control_points.size(), edited.size());
  EXPECT_DOUBLE_EQ(d.nodes.items()->control_points.front().northing, edited.front().northing);
}

TEST(NodeManager, ATargetListWithoutOneAStationTracksIsRefusedAndChangesNothing) {
  demo_nodes d;
  const auto& station = d.config.stations.at(0);
  ASSERT_FALSE(station.targets.empty());
  const auto refused = d.nodes.replace_targets({});
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, make_error_code(errc::invalid_value));
  EXPECT_NE(refused.error().message.find("target \"" + station.targets.front() + '"'),
            std::string::npos)
      << refused.error().message;
  EXPECT_EQ(d.nodes.items()->targets.size(), d.config.targets.size());
  ASSERT_TRUE(d.nodes.replace_targets(d.config.targets));
}

}  // namespace
}  // namespace gyrorts::service

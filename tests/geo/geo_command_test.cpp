// geo_command_test.cpp: `gyrorts geo ...` (the command function, with stdout and stderr captured).
#include "app/cli/command.hpp"
#include "geo/angles.hpp"
#include "geo/crs.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace gyrorts::cli {
int geo_command(std::span<char* const> args);
}

namespace gyrorts::geo {
namespace {

struct run_result {
  int code = 0;
  std::string out;
  std::string err;
};

run_result run(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  std::ostringstream out;
  std::ostringstream err;
  std::streambuf* old_out = std::cout.rdbuf(out.rdbuf());
  std::streambuf* old_err = std::cerr.rdbuf(err.rdbuf());
  const int code = cli::geo_command(argv);
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  return {code, out.str(), err.str()};
}

TEST(GeoCommand, ConvergenceInTheZoneOfEq1b) {
  // A point of tm-reference.csv: 49.483655352 N 121.412129780 E, CM 120, GeographicLib gives
  // N 5484375.759068, E 602322.278804, convergence 3865.041992", scale 1.000128552745.
  const run_result r = run({"convergence", "--lat", "49.483655352", "--lon", "121.412129780"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty());
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.size(), 7u);
  EXPECT_EQ(j.at("crs"), "EPSG:4549");
  EXPECT_EQ(j.at("central_meridian_deg"), 120.0);
  EXPECT_NEAR(j.at("northing").get<double>(), 5484375.759068, 0.001);
  EXPECT_NEAR(j.at("easting").get<double>(), 602322.278804, 0.001);
  EXPECT_NEAR(j.at("convergence_arcsec").get<double>(), 3865.041992, 0.001);
  EXPECT_NEAR(j.at("scale_factor").get<double>(), 1.000128552745, 1e-9);
  EXPECT_NEAR(j.at("convergence_approx_arcsec").get<double>(),
              (121.412129780 - 120.0) * 3600.0 * std::sin(deg_to_rad(49.483655352)), 1e-6);
  EXPECT_EQ(r.out.back(), '\n');
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1);  // one line
}

TEST(GeoCommand, ConvergenceInAGivenCrs) {
  const run_result r = run({"convergence", "--lat", "35", "--lon", "118", "--crs", "EPSG:4549"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("crs"), "EPSG:4549");
  EXPECT_EQ(j.at("central_meridian_deg"), 120.0);
  EXPECT_LT(j.at("convergence_arcsec").get<double>(), 0.0);  // west of the central meridian
  const grid_point g = crs::from_definition("EPSG:4549").forward(35.0, 118.0);
  EXPECT_DOUBLE_EQ(j.at("northing").get<double>(), g.northing);
}

TEST(GeoCommand, EllipseGyroIsTable4) {
  const run_result r = run({"ellipse-gyro", "--major", "0.01757", "--distance", "76.588"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.size(), 1u);
  EXPECT_NEAR(j.at("gyro_error_arcsec").get<double>(), 47.3191, 0.00005);
}

TEST(GeoCommand, BadInputExits2WithOneLine) {
  const std::vector<std::vector<std::string>> cases{
      {"convergence", "--lat", "abc", "--lon", "120"},
      {"convergence", "--lat", "35x", "--lon", "120"},
      {"convergence", "--lat", "91", "--lon", "120"},
      {"convergence", "--lat", "nan", "--lon", "120"},
      {"convergence", "--lat", "35", "--lon", "120", "--crs", "EPSG:99999"},
      {"convergence", "--lat", "35", "--lon", "120", "--crs", "EPSG:4490"},
      {"convergence", "--lat", "35"},
      {"convergence", "--lat", "35", "--lon"},
      {"convergence", "--lat", "35", "--lon", "120", "--bogus", "1"},
      {"ellipse-gyro", "--major", "0.01", "--distance", "0"},
      {"ellipse-gyro", "--major", "-1", "--distance", "10"},
      {"ellipse-gyro", "--major", "x", "--distance", "10"},
      {"nonsense"},
      {},
  };
  for (const auto& c : cases) {
    const run_result r = run(c);
    std::string joined;
    for (const auto& a : c) joined += a + " ";
    EXPECT_EQ(r.code, 2) << joined;
    EXPECT_TRUE(r.out.empty()) << joined;
    ASSERT_FALSE(r.err.empty()) << joined;
    // One line saying what is wrong, then the usage line.
    const auto nl = r.err.find('\n');
    ASSERT_NE(nl, std::string::npos) << joined << ": " << r.err;
    EXPECT_EQ(r.err.find('\n', nl + 1), r.err.size() - 1) << joined << ": " << r.err;
    EXPECT_EQ(r.err.compare(nl + 1, 18, "usage: gyrorts geo"), 0) << joined << ": " << r.err;
  }
  EXPECT_EQ(run({"convergence", "--lat", "35", "--lon", "120", "--bogus", "1"}).err,
            "gyrorts geo convergence: unknown option '--bogus'\n"
            "usage: gyrorts geo convergence --lat DEG --lon DEG [--crs CRS] [--pretty]\n");
  EXPECT_NE(run({"convergence", "--lat", "35", "--lon", "120", "--crs", "EPSG:99999"})
                .err.find("EPSG:99999"),
            std::string::npos);
}

}  // namespace
}  // namespace gyrorts::geo

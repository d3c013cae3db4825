// geographiclib_oracle.hpp: GeographicLib's TransverseMercatorProj (geographiclib-tools) run as a
// child process: the independent exact transverse Mercator that geodetic results are checked by.
#pragma once

#include "tests/support/child_process.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gyrorts::test {

// The CGCS2000 ellipsoid (EPSG:1024): a and 1/f.
inline constexpr const char* cgcs2000_a = "6378137";
inline constexpr const char* cgcs2000_f = "1/298.257222101";

struct tm_zone {
  double central_meridian_deg = 0.0;
  double scale = 1.0;
  double false_easting = 500000.0;
  double false_northing = 0.0;
};

struct oracle_geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

// A program on PATH (the tools live in /usr/bin on Debian); throws naming it when absent.
inline std::string program_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const auto candidate = std::filesystem::path(dir) / name;
    if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  throw std::runtime_error(name + " is not installed (scripts/bootstrap installs it)");
}

// Grid (northing, easting) -> geodetic with `TransverseMercatorProj -r` on the CGCS2000 ellipsoid:
// the exact algorithm (Karney 2011), its default. One child process for all the points.
inline std::vector<oracle_geodetic> oracle_inverse(
    const tm_zone& zone, const std::vector<std::pair<double, double>>& northing_easting) {
  static std::atomic<int> calls{0};
  const auto dir =
      std::filesystem::temp_directory_path() / ("gyrorts-tm-oracle-" + std::to_string(::getpid()) +
                                                "-" + std::to_string(calls.fetch_add(1)));
  std::filesystem::create_directories(dir);
  const auto in_path = dir / "in.txt", out_path = dir / "out.txt";
  {
    std::ofstream in(in_path);
    in << std::setprecision(17);
    // The tool's x and y are relative to the natural origin: no false easting or northing.
    for (const auto& [n, e] : northing_easting)
      in << (e - zone.false_easting) << ' ' << (n - zone.false_northing) << '\n';
  }
  std::ostringstream lon0, k0;
  lon0 << std::setprecision(17) << zone.central_meridian_deg;
  k0 << std::setprecision(17) << zone.scale;
  child_process tool({{program_on_path("TransverseMercatorProj"), "-r", "-l", lon0.str(), "-k",
                       k0.str(), "-e", cgcs2000_a, cgcs2000_f, "-p", "12", "--input-file",
                       in_path.string(), "--output-file", out_path.string()},
                      {},
                      output::discard(),
                      output::inherit()});
  const auto status = tool.wait(std::chrono::seconds(60));
  if (!status || *status != 0) throw std::runtime_error("TransverseMercatorProj failed");
  std::vector<oracle_geodetic> out;
  std::ifstream result(out_path);
  std::string line;
  while (std::getline(result, line)) {
    std::istringstream fields(line);
    oracle_geodetic g;
    double gamma = 0.0, k = 0.0;
    if (!(fields >> g.lat_deg >> g.lon_deg >> gamma >> k))
      throw std::runtime_error("TransverseMercatorProj printed: " + line);
    out.push_back(g);
  }
  std::filesystem::remove_all(dir);
  if (out.size() != northing_easting.size())
    throw std::runtime_error("TransverseMercatorProj answered " + std::to_string(out.size()) +
                             " of " + std::to_string(northing_easting.size()) + " points");
  return out;
}

}  // namespace gyrorts::test

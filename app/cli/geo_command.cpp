// geo_command.cpp: `gyrorts geo convergence|ellipse-gyro`, the geodetic core from the command line.
#include "app/cli/command.hpp"
#include "drivers/cli/options.hpp"
#include "geo/angles.hpp"
#include "geo/crs.hpp"
#include "geo/statistics.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::cli {

namespace {

constexpr std::string_view convergence_usage =
    "usage: gyrorts geo convergence --lat DEG --lon DEG [--crs CRS] [--pretty]\n"
    "  The meridian convergence and the scale factor at a point (CGCS2000 3-degree zone unless\n"
    "  --crs names another CRS), as one JSON document (--pretty indents it).\n"
    "  Exit: 0 done, 2 bad usage or bad input.\n";
constexpr std::string_view ellipse_usage =
    "usage: gyrorts geo ellipse-gyro --major M --distance M [--pretty]\n"
    "  The gyro azimuth error that a position error ellipse's major semi-axis implies at a\n"
    "  distance, as one JSON document (--pretty indents it).\n"
    "  Exit: 0 done, 2 bad usage or bad input.\n";
constexpr std::string_view usage_text =
    "usage: gyrorts geo convergence|ellipse-gyro [OPTIONS]\n"
    "  gyrorts geo convergence --lat DEG --lon DEG [--crs CRS] [--pretty]\n"
    "  gyrorts geo ellipse-gyro --major M --distance M [--pretty]\n"
    "  'gyrorts geo SUBCOMMAND --help' describes each.\n";

// Bad usage or input: reported on one line and the usage line, exit code 2.
using bad_input = cli::usage_error;

// The options of a geo subcommand: each known one at most once, no positionals.
struct options {
  std::map<std::string, std::string> values;
  bool help = false;
  bool pretty = false;
  const std::string& at(const std::string& name) const { return values.at(name); }
  auto find(const std::string& name) const { return values.find(name); }
  auto end() const { return values.end(); }
};

options parse_options(std::span<char* const> args, std::initializer_list<cli::option> allowed) {
  std::vector<cli::option> known(allowed);
  known.push_back({"--pretty", ""});
  const auto parsed = cli::parse(args, known);
  options out;
  out.help = parsed.help || parsed.version;
  out.pretty = parsed.has("--pretty");
  for (const auto& [name, value] : parsed.values)
    if (name != "--pretty") out.values.emplace(name, value);
  return out;
}

double number_option(const options& o, const std::string& name) {
  const auto it = o.find(name);
  if (it == o.end()) throw bad_input("option '" + name + "' is required");
  return cli::to_double(name, it->second);
}

void print(const nlohmann::json& out, bool pretty) {
  std::cout << (pretty ? out.dump(2) : out.dump()) << "\n";
}

// JSON number, or null when the value is not defined (a CRS without a central meridian).
nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

int convergence(std::span<char* const> args) {
  const auto options = parse_options(args, {{"--lat", "DEG"}, {"--lon", "DEG"}, {"--crs", "CRS"}});
  if (options.help) {
    std::cout << convergence_usage;
    return 0;
  }
  const double lat = number_option(options, "--lat");
  const double lon = number_option(options, "--lon");
  if (lat < -90.0 || lat > 90.0)
    throw bad_input("--lat " + options.at("--lat") + " outside [-90, 90]");
  if (lon < -180.0 || lon > 180.0)
    throw bad_input("--lon " + options.at("--lon") + " outside [-180, 180]");
  std::optional<geo::crs> c;
  try {
    const auto it = options.find("--crs");
    c = geo::crs::of_site(it == options.end() ? "" : it->second, lat, lon);
  } catch (const std::invalid_argument& e) {
    throw bad_input(e.what());
  }
  geo::grid_point grid;
  geo::projection_factors factors;
  try {
    grid = c->forward(lat, lon);
    factors = c->factors(lat, lon);
  } catch (const std::invalid_argument& e) {
    throw bad_input(e.what());
  }
  const double cm = c->central_meridian_deg();
  const nlohmann::json out{
      {"crs", c->epsg() != 0 ? "EPSG:" + std::to_string(c->epsg()) : c->definition()},
      {"central_meridian_deg", number_or_null(cm)},
      {"northing", grid.northing},
      {"easting", grid.easting},
      {"convergence_arcsec", geo::rad_to_arcsec(factors.convergence)},
      {"convergence_approx_arcsec",
       number_or_null(geo::rad_to_arcsec(geo::convergence_approx(lat, lon, cm)))},
      {"scale_factor", factors.scale_factor},
  };
  print(out, options.pretty);
  return 0;
}

int ellipse_gyro(std::span<char* const> args) {
  const auto options = parse_options(args, {{"--major", "M"}, {"--distance", "M"}});
  if (options.help) {
    std::cout << ellipse_usage;
    return 0;
  }
  const double major = number_option(options, "--major");
  const double distance = number_option(options, "--distance");
  if (major < 0.0) throw bad_input("--major must not be negative");
  if (!(distance > 0.0)) throw bad_input("--distance must be positive");
  const nlohmann::json out{
      {"gyro_error_arcsec", geo::rad_to_arcsec(geo::gyro_error_estimate(major, distance))}};
  print(out, options.pretty);
  return 0;
}

}  // namespace

int geo_command(std::span<char* const> args) {
  std::string_view program = "gyrorts geo", usage = usage_text;
  try {
    if (args.empty()) throw bad_input("missing subcommand (convergence or ellipse-gyro)");
    const std::string_view sub = args[0];
    if (sub == "convergence") {
      program = "gyrorts geo convergence";
      usage = convergence_usage;
      return convergence(args.subspan(1));
    }
    if (sub == "ellipse-gyro") {
      program = "gyrorts geo ellipse-gyro";
      usage = ellipse_usage;
      return ellipse_gyro(args.subspan(1));
    }
    if (sub == "--help" || sub == "-h" || sub == "help") {
      std::cout << usage_text;
      return 0;
    }
    if (sub.starts_with("-"))
      throw bad_input("unknown option '" + std::string(sub.substr(0, sub.find('='))) + "'");
    throw bad_input("unknown subcommand '" + std::string(sub) + "'");
  } catch (const bad_input& e) {
    return cli::report_usage_error(std::cerr, program, e.what(), cli::first_line(usage));
  }
}

}  // namespace gyrorts::cli

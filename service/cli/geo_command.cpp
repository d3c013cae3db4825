// geo_command.cpp: `gyrorts geo convergence|ellipse-gyro`, the geodetic core from the command line.
#include "geo/angles.hpp"
#include "geo/crs.hpp"
#include "geo/statistics.hpp"
#include "service/cli/command.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gyrorts::cli {

namespace {

constexpr std::string_view usage_text =
    "usage: gyrorts geo convergence --lat DEG --lon DEG [--crs CRS]\n"
    "       gyrorts geo ellipse-gyro --major M --distance M\n";

// Bad usage or input: reported on one line, exit code 2.
struct bad_input : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// --name value pairs; every name must be one of `allowed`, and appear once.
std::map<std::string, std::string> parse_options(std::span<char* const> args,
                                                 std::initializer_list<std::string_view> allowed) {
  std::map<std::string, std::string> out;
  for (std::size_t i = 0; i < args.size(); i += 2) {
    const std::string_view name = args[i];
    bool known = false;
    for (std::string_view a : allowed) known = known || a == name;
    if (!known) throw bad_input("unknown option '" + std::string(name) + "'");
    if (i + 1 >= args.size()) throw bad_input("option " + std::string(name) + " needs a value");
    if (!out.emplace(std::string(name), args[i + 1]).second) {
      throw bad_input("option " + std::string(name) + " given twice");
    }
  }
  return out;
}

double number_option(const std::map<std::string, std::string>& options, const std::string& name) {
  const auto it = options.find(name);
  if (it == options.end()) throw bad_input("missing " + name);
  const std::string& text = it->second;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw bad_input(name + " '" + text + "' is not a number");
  }
  return value;
}

// JSON number, or null when the value is not defined (a CRS without a central meridian).
nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

int convergence(std::span<char* const> args) {
  const auto options = parse_options(args, {"--lat", "--lon", "--crs"});
  const double lat = number_option(options, "--lat");
  const double lon = number_option(options, "--lon");
  if (lat < -90.0 || lat > 90.0)
    throw bad_input("--lat " + options.at("--lat") + " outside [-90, 90]");
  if (lon < -180.0 || lon > 180.0)
    throw bad_input("--lon " + options.at("--lon") + " outside [-180, 180]");
  std::optional<geo::crs> c;
  try {
    const auto it = options.find("--crs");
    c = it == options.end() ? geo::crs::cgcs2000_zone(lat, lon)
                            : geo::crs::from_definition(it->second);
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
  std::cout << out.dump() << "\n";
  return 0;
}

int ellipse_gyro(std::span<char* const> args) {
  const auto options = parse_options(args, {"--major", "--distance"});
  const double major = number_option(options, "--major");
  const double distance = number_option(options, "--distance");
  if (major < 0.0) throw bad_input("--major must not be negative");
  if (!(distance > 0.0)) throw bad_input("--distance must be positive");
  const nlohmann::json out{
      {"gyro_error_arcsec", geo::rad_to_arcsec(geo::gyro_error_estimate(major, distance))}};
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace

int geo_command(std::span<char* const> args) {
  try {
    if (args.empty()) throw bad_input("missing subcommand (convergence or ellipse-gyro)");
    const std::string_view sub = args[0];
    if (sub == "convergence") return convergence(args.subspan(1));
    if (sub == "ellipse-gyro") return ellipse_gyro(args.subspan(1));
    if (sub == "--help" || sub == "help") {
      std::cout << usage_text;
      return 0;
    }
    throw bad_input("unknown subcommand '" + std::string(sub) + "'");
  } catch (const bad_input& e) {
    std::cerr << "gyrorts geo: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace gyrorts::cli

// gyro_calibrations_command.cpp: `gyrorts gyro-calibrations --db URL [--instrument SERIAL]
// [--site ID]`: the stored gyro calibrations as one JSON document.
#include "app/cli/command.hpp"
#include "drivers/cli/options.hpp"
#include "service/records/gyro_calibration.hpp"
#include "service/store/gyro_calibrations.hpp"
#include "service/store/pg_util.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

namespace gyrorts::cli {

namespace {

constexpr const char* usage_text =
    "usage: gyrorts gyro-calibrations [--db URL] [--instrument SERIAL] [--site ID] [--pretty]\n"
    "  Prints the gyro calibrations the stations determined, oldest first, as JSON:\n"
    "  {\"gyro_calibrations\": [...]}, each with its site, station, instrument, runs, constant,\n"
    "  sigmas, run values, outlier test and acceptance (docs/api.md).\n"
    "  --db URL             PostgreSQL URL (default: $GYRORTS_DB_URL)\n"
    "  --instrument SERIAL  only the calibrations of the instrument with this serial number\n"
    "  --site ID            only the calibrations of this site\n"
    "  --pretty             indent the JSON\n"
    "  -h, --help           this text     --version  the version and git commit\n"
    "  Exit: 0 done, 1 failed (the database), 2 bad usage.\n";

int usage(const std::string& why) {
  return cli::report_usage_error(std::cerr, "gyrorts gyro-calibrations", why,
                                 cli::first_line(usage_text));
}

}  // namespace

int gyro_calibrations_command(std::span<char* const> args) {
  static constexpr std::array<cli::option, 4> known{
      {{"--db", "URL"}, {"--instrument", "SERIAL"}, {"--site", "ID"}, {"--pretty", ""}}};
  cli::parsed_args parsed;
  try {
    parsed = cli::parse(args, known);
  } catch (const cli::usage_error& e) {
    return usage(e.what());
  }
  if (parsed.help || parsed.version) {
    std::cout << usage_text;
    return 0;
  }
  std::optional<std::string> db = parsed.get("--db");
  if (!db) {
    if (const char* env = std::getenv("GYRORTS_DB_URL"); env != nullptr && *env != '\0') db = env;
  }
  if (!db) return usage("no database: give --db URL or set GYRORTS_DB_URL");
  const auto serial = parsed.get("--instrument");
  const auto site = parsed.get("--site");
  try {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& c : service::store::all_gyro_calibrations(*db, serial)) {
      if (site && c.site != *site) continue;
      auto j = service::records::to_json(c);
      j["site"] = c.site;
      list.push_back(std::move(j));
    }
    const nlohmann::json doc = {{"gyro_calibrations", std::move(list)}};
    std::cout << doc.dump(parsed.has("--pretty") ? 2 : -1) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "gyrorts gyro-calibrations: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace gyrorts::cli

// migrate_command.cpp: `gyrorts migrate --db URL [--migrations DIR]`: applies pending migrations.
#include "app/cli/command.hpp"
#include "drivers/cli/options.hpp"
#include "service/store/migrations.hpp"
#include "service/store/pg_util.hpp"

#include <array>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

namespace gyrorts::cli {

namespace {

constexpr const char* usage_text =
    "usage: gyrorts migrate [--db URL] [--migrations DIR]\n"
    "  Applies the pending migrations in order.\n"
    "  --db URL          PostgreSQL URL (default: $GYRORTS_DB_URL)\n"
    "  --migrations DIR  the NNNN_name.sql files (default: $GYRORTS_MIGRATIONS_DIR,\n"
    "                    else found next to the executable, else ./migrations)\n"
    "  -h, --help        this text     --version  the version and git commit\n"
    "  Exit: 0 done, 1 failed (the database, a migration), 2 bad usage.\n";

int usage(const std::string& why) {
  return cli::report_usage_error(std::cerr, "gyrorts migrate", why, cli::first_line(usage_text));
}

}  // namespace

int migrate_command(std::span<char* const> args) {
  static constexpr std::array<cli::option, 2> known{{{"--db", "URL"}, {"--migrations", "DIR"}}};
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
  std::optional<std::filesystem::path> dir;
  if (const auto m = parsed.get("--migrations")) dir = std::filesystem::path(*m);
  if (!db) {
    if (const char* env = std::getenv("GYRORTS_DB_URL"); env != nullptr && *env != '\0') db = env;
  }
  if (!db) return usage("no database: give --db URL or set GYRORTS_DB_URL");
  const std::filesystem::path where = service::store::locate_migrations_dir(dir);
  try {
    const auto report = service::store::apply_migrations(*db, where);
    for (const auto& f : report.applied) std::cout << "applied " << f << "\n";
    for (const auto& f : report.unknown)
      std::cerr << "warning: the database has migration " << f << " that " << where.string()
                << " does not\n";
    std::cout << "schema up to date: " << report.applied.size() << " applied, "
              << report.already_applied.size() << " already applied (" << where.string() << ")\n";
    return 0;
  } catch (const service::store::migration_error& e) {
    std::cerr << "gyrorts migrate: " << e.what() << "\n";
    return 1;
  } catch (const service::store::db_unavailable& e) {
    std::cerr << "gyrorts migrate: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace gyrorts::cli

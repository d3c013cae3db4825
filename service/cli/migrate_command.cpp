// migrate_command.cpp: `gyrorts migrate --db URL [--migrations DIR]`: applies pending migrations.
#include "service/cli/command.hpp"
#include "service/store/migrations.hpp"
#include "service/store/pg_util.hpp"

#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

namespace gyrorts::cli {

namespace {

int usage(const std::string& why) {
  std::cerr << "gyrorts migrate: " << why
            << "\nusage: gyrorts migrate [--db URL] [--migrations DIR]\n"
               "  --db URL          PostgreSQL URL (default: $GYRORTS_DB_URL)\n"
               "  --migrations DIR  the NNNN_name.sql files (default: $GYRORTS_MIGRATIONS_DIR,\n"
               "                    else found next to the executable, else ./migrations)\n";
  return 2;
}

}  // namespace

int migrate_command(std::span<char* const> args) {
  std::optional<std::string> db;
  std::optional<std::filesystem::path> dir;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if ((a == "--db" || a == "--migrations") && i + 1 < args.size()) {
      if (a == "--db")
        db = args[++i];
      else
        dir = std::filesystem::path(args[++i]);
    } else if (a == "--help" || a == "-h") {
      usage("applies the migrations in order");
      return 0;
    } else {
      return usage("unexpected argument '" + std::string(a) + "'");
    }
  }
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

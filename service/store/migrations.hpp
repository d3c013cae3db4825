// migrations.hpp: applies migrations/NNNN_name.sql in order under an advisory lock, recording each
// in schema_migrations with its SHA-256; refuses an applied migration that was edited since.
#pragma once

#include "service/store/store_error.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::service::store {

struct migration_file {
  int version = 0;       // NNNN
  std::string filename;  // NNNN_name.sql
  std::filesystem::path path;
};

// The *.sql files of `dir` sorted by version. Every .sql file must be named NNNN_name.sql (four
// digits, then [a-z0-9_]); other files are ignored. Throws migration_error.
std::vector<migration_file> list_migrations(const std::filesystem::path& dir);

struct migration_report {
  std::vector<std::string> applied;          // applied by this call, in order
  std::vector<std::string> already_applied;  // found applied with the same checksum
  std::vector<std::string> unknown;          // recorded in the database, no such file here
};

// Connects to `db_url`, takes pg_advisory_lock(schema_lock_key), creates schema_migrations if
// needed, verifies the checksum of every applied migration (before applying anything), then
// applies each pending file in its own transaction together with its schema_migrations row.
// Throws migration_error (edited or bad files, failing SQL) or db_unavailable.
migration_report apply_migrations(const std::string& db_url, const std::filesystem::path& dir);

// Where the migrations are: `flag` if given, else $GYRORTS_MIGRATIONS_DIR, else the first of
// <exe dir>/../share/gyrorts/migrations, <exe dir>/../migrations, <exe dir>/../../migrations,
// <exe dir>/../../../migrations that holds a 0001_*.sql, else ./migrations.
std::filesystem::path locate_migrations_dir(const std::optional<std::filesystem::path>& flag);

}  // namespace gyrorts::service::store

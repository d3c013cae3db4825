// migrations.cpp: listing, checksumming (PostgreSQL's sha256()) and applying migrations.
#include "service/store/migrations.hpp"

#include "service/store/pg_util.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <string_view>

namespace gyrorts::service::store {

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw migration_error(p.filename().string(), "cannot read migration " + p.string());
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The checksum of a file: hex SHA-256 of its bytes, computed by PostgreSQL (sha256(bytea)).
std::string checksum(pqxx::connection& c, const std::string& content) {
  pqxx::nontransaction tx(c);
  return tx.exec_params1("SELECT encode(sha256(convert_to($1, 'UTF8')), 'hex')", content)[0]
      .as<std::string>();
}

// NNNN_name.sql with name in [a-z0-9_]+: the version, or -1. (Not std::regex: GCC 12 at -O2 with
// the sanitizers warns inside <regex>.)
int version_of(std::string_view name) {
  constexpr std::string_view ext = ".sql";
  if (name.size() < 4 + 1 + 1 + ext.size() || !name.ends_with(ext) || name[4] != '_') return -1;
  int version = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    version = version * 10 + (name[i] - '0');
  }
  for (const char c : name.substr(5, name.size() - 5 - ext.size()))
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return -1;
  return version;
}

bool has_first_migration(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().starts_with("0001_") && e.path().extension() == ".sql")
      return true;
  return false;
}

}  // namespace

std::vector<migration_file> list_migrations(const fs::path& dir) {
  if (!fs::is_directory(dir))
    throw migration_error("", "migrations directory " + dir.string() + " does not exist");
  std::vector<migration_file> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".sql") continue;
    const int version = version_of(name);
    if (version < 0)
      throw migration_error(
          name, "migration file " + name + " is not named NNNN_name.sql (four digits, [a-z0-9_])");
    out.push_back({version, name, e.path()});
  }
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.version < b.version; });
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i].version == out[i - 1].version)
      throw migration_error(out[i].filename, "migrations " + out[i - 1].filename + " and " +
                                                 out[i].filename + " have the same number");
  return out;
}

migration_report apply_migrations(const std::string& db_url, const fs::path& dir) {
  const std::vector<migration_file> files = list_migrations(dir);
  std::vector<std::string> contents;
  for (const auto& f : files) contents.push_back(read_file(f.path));

  auto conn = connect(db_url, "gyrorts-migrate");
  {
    pqxx::nontransaction tx(*conn);
    tx.exec_params("SELECT pg_advisory_lock($1)", schema_lock_key);
    tx.exec(
        "CREATE TABLE IF NOT EXISTS schema_migrations ("
        " version integer PRIMARY KEY,"
        " filename text NOT NULL,"
        " checksum text NOT NULL,"
        " applied_at timestamptz NOT NULL DEFAULT now())");
  }
  std::map<int, std::pair<std::string, std::string>> recorded;  // version -> (filename, checksum)
  {
    pqxx::nontransaction tx(*conn);
    for (const auto& row : tx.exec("SELECT version, filename, checksum FROM schema_migrations"))
      recorded[row[0].as<int>()] = {row[1].as<std::string>(), row[2].as<std::string>()};
  }

  migration_report report;
  std::vector<std::string> sums;
  for (std::size_t i = 0; i < files.size(); ++i) {
    sums.push_back(checksum(*conn, contents[i]));
    const auto it = recorded.find(files[i].version);
    if (it == recorded.end()) continue;
    if (it->second.second != sums[i])
      throw migration_error(
          files[i].filename,
          "migration " + files[i].filename + " was applied (as " + it->second.first + ", sha256 " +
              it->second.second + ") but the file now has sha256 " + sums[i] +
              ": an applied migration must not be edited; add a new migration instead");
    report.already_applied.push_back(files[i].filename);
  }
  for (const auto& [version, rec] : recorded) {
    const bool known = std::any_of(files.begin(), files.end(),
                                   [&v = version](const auto& f) { return f.version == v; });
    if (!known) report.unknown.push_back(rec.first);
  }

  for (std::size_t i = 0; i < files.size(); ++i) {
    if (recorded.contains(files[i].version)) continue;
    try {
      pqxx::work tx(*conn);
      tx.exec(contents[i]);
      tx.exec_params(
          "INSERT INTO schema_migrations (version, filename, checksum) VALUES ($1, $2, $3)",
          files[i].version, files[i].filename, sums[i]);
      tx.commit();
    } catch (const pqxx::broken_connection& e) {
      throw db_unavailable(std::string("lost the connection while applying ") + files[i].filename +
                           ": " + e.what());
    } catch (const pqxx::sql_error& e) {
      throw migration_error(files[i].filename,
                            "migration " + files[i].filename + " failed: " + e.what());
    }
    report.applied.push_back(files[i].filename);
  }
  pqxx::nontransaction tx(*conn);
  tx.exec_params("SELECT pg_advisory_unlock($1)", schema_lock_key);
  return report;
}

fs::path locate_migrations_dir(const std::optional<fs::path>& flag) {
  if (flag) return *flag;
  if (const char* env = std::getenv("GYRORTS_MIGRATIONS_DIR"); env != nullptr && *env != '\0')
    return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path d = exe.parent_path();
    for (const fs::path& c : {d / "../share/gyrorts/migrations", d / "../migrations",
                              d / "../../migrations", d / "../../../migrations"})
      if (has_first_migration(c)) return fs::weakly_canonical(c, ec);
  }
  return "migrations";
}

}  // namespace gyrorts::service::store

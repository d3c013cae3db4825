// migrations_test.cpp: migrations from an empty database, an idempotent second run, the checksum
// refusal of an edited migration, bad names, concurrent runs, and `gyrorts migrate`.
#include "service/store/migrations.hpp"
#include "tests/store/test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <span>
#include <thread>

namespace gyrorts::cli {
int migrate_command(std::span<char* const> args);
}

namespace gyrorts::store_test {
namespace {

namespace fs = std::filesystem;
using service::store::apply_migrations;
using service::store::migration_error;

// The migration files of a directory by name, listed independently of the store's code.
std::vector<std::string> sql_files(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".sql") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Everything a migration could change, as text: columns, indexes, constraints, migrations rows.
std::string schema_snapshot(const std::string& url) {
  return query_value(url,
                     "SELECT string_agg(x, E'\\n' ORDER BY x) FROM ("
                     " SELECT table_name || '.' || column_name || ' ' || data_type || ' ' ||"
                     "   coalesce(column_default, '') AS x FROM information_schema.columns"
                     "   WHERE table_schema = 'public'"
                     " UNION ALL SELECT indexdef FROM pg_indexes WHERE schemaname = 'public'"
                     " UNION ALL SELECT conname || ' ' || pg_get_constraintdef(oid) FROM"
                     "   pg_constraint WHERE connamespace = 'public'::regnamespace"
                     " UNION ALL SELECT version || ' ' || filename || ' ' || checksum || ' ' ||"
                     "   applied_at FROM schema_migrations) s");
}

void copy_dir(const fs::path& from, const fs::path& to) {
  for (const auto& e : fs::directory_iterator(from))
    fs::copy_file(e.path(), to / e.path().filename());
}

TEST(Migrations, FromEmptyAppliesEveryFileInOrder) {
  scratch_db db;
  EXPECT_EQ(query_value(db.url(), "SELECT count(*) FROM pg_extension WHERE extname = 'postgis'"),
            "0");
  const auto report = apply_migrations(db.url(), migrations_dir());
  EXPECT_EQ(report.applied, sql_files(migrations_dir()));
  EXPECT_TRUE(report.already_applied.empty());

  for (const char* table : {"instruments", "stations", "control_points", "targets",
                            "gyro_calibrations", "setups", "events", "fixes", "schema_migrations"})
    EXPECT_EQ(query_value(db.url(),
                          std::string("SELECT to_regclass('public.") + table + "') IS NOT NULL"),
              "t")
        << table;
  EXPECT_EQ(query_value(db.url(),
                        "SELECT pg_get_constraintdef(oid) FROM pg_constraint"
                        " WHERE conrelid = 'fixes'::regclass AND contype = 'p'"),
            "PRIMARY KEY (station, seq)");
  EXPECT_EQ(query_value(db.url(),
                        "SELECT indexdef FROM pg_indexes WHERE indexname = "
                        "'fixes_target_time'"),
            "CREATE INDEX fixes_target_time ON public.fixes USING btree (target, measured_at)");
  EXPECT_EQ(query_value(db.url(), "SELECT indexdef FROM pg_indexes WHERE indexname = 'fixes_geom'"),
            "CREATE INDEX fixes_geom ON public.fixes USING gist (geom)");
  EXPECT_EQ(query_value(db.url(),
                        "SELECT type || coord_dimension FROM geometry_columns"
                        " WHERE f_table_name = 'fixes' AND f_geometry_column = 'geom'"),
            "POINT3");

  // The recorded checksum is the SHA-256 of the file as sha256sum computes it.
  for (const auto& name : sql_files(migrations_dir())) {
    const std::string sum =
        run("sha256sum '" + (migrations_dir() / name).string() + "' | cut -d' ' -f1");
    EXPECT_EQ(query_value(db.url(),
                          "SELECT checksum FROM schema_migrations WHERE filename = '" + name + "'"),
              sum)
        << name;
  }
}

TEST(Migrations, SecondRunChangesNothing) {
  scratch_db db;
  apply_migrations(db.url(), migrations_dir());
  const std::string before = schema_snapshot(db.url());
  const auto report = apply_migrations(db.url(), migrations_dir());
  EXPECT_TRUE(report.applied.empty());
  EXPECT_EQ(report.already_applied, sql_files(migrations_dir()));
  EXPECT_EQ(schema_snapshot(db.url()), before);
}

TEST(Migrations, EditedAppliedMigrationIsRefusedNamingTheFile) {
  scratch_db db;
  temp_dir dir;
  copy_dir(migrations_dir(), dir.path());
  apply_migrations(db.url(), dir.path());
  const std::string before = schema_snapshot(db.url());
  {
    std::ofstream edit(dir.path() / "0002_setups_events.sql", std::ios::app);
    edit << "-- an edit after it was applied\n";
    std::ofstream next(dir.path() / "0099_later.sql");
    next << "CREATE TABLE later (id int);\n";
  }
  try {
    apply_migrations(db.url(), dir.path());
    ADD_FAILURE() << "an edited migration was accepted";
  } catch (const migration_error& e) {
    EXPECT_EQ(e.file(), "0002_setups_events.sql");
    EXPECT_NE(std::string(e.what()).find("0002_setups_events.sql"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("must not be edited"), std::string::npos);
  }
  EXPECT_EQ(query_value(db.url(), "SELECT to_regclass('public.later') IS NULL"), "t");
  EXPECT_EQ(schema_snapshot(db.url()), before);
}

TEST(Migrations, BadNamesAndDuplicateNumbersAreRefused) {
  temp_dir bad;
  std::ofstream(bad.path() / "12_short.sql") << "SELECT 1;\n";
  EXPECT_THROW(service::store::list_migrations(bad.path()), migration_error);
  temp_dir dup;
  std::ofstream(dup.path() / "0001_a.sql") << "SELECT 1;\n";
  std::ofstream(dup.path() / "0001_b.sql") << "SELECT 1;\n";
  std::ofstream(dup.path() / "README.md") << "ignored\n";
  EXPECT_THROW(service::store::list_migrations(dup.path()), migration_error);
}

TEST(Migrations, FailingSqlIsReportedAndNotRecorded) {
  scratch_db db;
  temp_dir dir;
  std::ofstream(dir.path() / "0001_ok.sql") << "CREATE TABLE a (id int);\n";
  std::ofstream(dir.path() / "0002_bad.sql") << "CREATE TABLE b (id int);\nSELECT nonsense(;\n";
  try {
    apply_migrations(db.url(), dir.path());
    ADD_FAILURE() << "bad SQL was accepted";
  } catch (const migration_error& e) {
    EXPECT_EQ(e.file(), "0002_bad.sql");
  }
  EXPECT_EQ(query_value(db.url(), "SELECT string_agg(filename, ',') FROM schema_migrations"),
            "0001_ok.sql");
  EXPECT_EQ(query_value(db.url(), "SELECT to_regclass('public.b') IS NULL"), "t");
}

TEST(Migrations, ConcurrentRunsApplyEachMigrationOnce) {
  scratch_db db;
  service::store::migration_report a, b;
  std::thread t1([&] { a = apply_migrations(db.url(), migrations_dir()); });
  std::thread t2([&] { b = apply_migrations(db.url(), migrations_dir()); });
  t1.join();
  t2.join();
  const auto all = sql_files(migrations_dir());
  EXPECT_EQ(a.applied.size() + b.applied.size(), all.size());
  EXPECT_TRUE(a.applied.empty() || b.applied.empty());
  EXPECT_EQ(query_value(db.url(), "SELECT count(*) FROM schema_migrations"),
            std::to_string(all.size()));
}

int migrate(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return cli::migrate_command(argv);
}

TEST(MigrateCommand, ExitCodes) {
  scratch_db db;
  temp_dir dir;
  copy_dir(migrations_dir(), dir.path());
  EXPECT_EQ(migrate({"--db", db.url(), "--migrations", dir.path().string()}), 0);
  EXPECT_EQ(migrate({"--db", db.url(), "--migrations", dir.path().string()}), 0);
  std::ofstream(dir.path() / "0001_site.sql", std::ios::app) << "-- edited\n";
  EXPECT_EQ(migrate({"--db", db.url(), "--migrations", dir.path().string()}), 1);
  EXPECT_EQ(migrate({"--db", db.url(), "--bogus"}), 2);
  EXPECT_EQ(migrate({"--db", "postgresql://nobody@127.0.0.1:1/none", "--migrations",
                     migrations_dir().string()}),
            1);
}

TEST(MigrationsDir, FlagThenEnvironment) {
  EXPECT_EQ(service::store::locate_migrations_dir(fs::path("/x/y")), fs::path("/x/y"));
  ::setenv("GYRORTS_MIGRATIONS_DIR", "/from/env", 1);
  EXPECT_EQ(service::store::locate_migrations_dir(std::nullopt), fs::path("/from/env"));
  // The flag wins over the environment (docs/configuration.md, "Precedence").
  EXPECT_EQ(service::store::locate_migrations_dir(fs::path("/from/flag")), fs::path("/from/flag"));
  ::unsetenv("GYRORTS_MIGRATIONS_DIR");
  // The test executable lives in <build>/tests/store: three levels below the source tree's root
  // only when the build directory is inside it; either way the result holds a 0001 migration or
  // is the ./migrations fallback.
  const fs::path found = service::store::locate_migrations_dir(std::nullopt);
  EXPECT_TRUE(found == fs::path("migrations") || fs::exists(found / "0001_site.sql")) << found;
}

}  // namespace
}  // namespace gyrorts::store_test

// load_smoke_test.cpp: gyrorts-load itself, briefly: 3 stations for 10 s against gyrorts serve with
// a scratch database in the test cluster; fixes arrive without a seq gap, the report is well
// formed.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pqxx/pqxx>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

// The test cluster's URL with another database name.
std::string with_database(const std::string& url, const std::string& name) {
  const auto slash = url.rfind('/');
  const auto query = url.find('?', slash);
  return url.substr(0, slash + 1) + name + (query == std::string::npos ? "" : url.substr(query));
}

class scratch_database {
 public:
  scratch_database(std::string admin_url, std::string name)
      : admin_(std::move(admin_url)), name_(std::move(name)) {
    pqxx::connection c(admin_);
    pqxx::nontransaction tx(c);
    tx.exec("DROP DATABASE IF EXISTS " + name_);
    tx.exec("CREATE DATABASE " + name_);
  }
  ~scratch_database() {
    try {
      pqxx::connection c(admin_);
      pqxx::nontransaction tx(c);
      tx.exec("DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
    } catch (const std::exception&) {
      // The cluster went away: nothing to drop.
    }
  }
  scratch_database(const scratch_database&) = delete;
  scratch_database& operator=(const scratch_database&) = delete;
  std::string url() const { return with_database(admin_, name_); }

 private:
  std::string admin_;
  std::string name_;
};

TEST(load_smoke, three_stations_without_gaps) {
  const char* admin = std::getenv("GYRORTS_TEST_DB_URL");
  ASSERT_TRUE(admin != nullptr && *admin != '\0')
      << "GYRORTS_TEST_DB_URL is not set: this test needs PostgreSQL (scripts/test sets it)";
  const std::string suffix = std::to_string(getpid());
  const scratch_database db(admin, "gyrorts_load_smoke_" + suffix);
  const std::filesystem::path work =
      std::filesystem::temp_directory_path() / ("gyrorts-load-smoke-" + suffix);
  std::filesystem::remove_all(work);
  const auto report_path = work / "report.json";
  std::filesystem::create_directories(work);

  const std::string command = std::string(GYRORTS_LOAD_BIN) +
                              " --stations 3 --rate 10 --clients 2 --duration 10 --warmup 2"
                              " --setup-timeout 240 --check --db '" +
                              db.url() + "' --work '" + work.string() + "' --json '" +
                              report_path.string() + "' > '" + (work / "out.txt").string() +
                              "' 2>&1";
  const int rc = std::system(command.c_str());
  std::ifstream out_text(work / "out.txt");
  const std::string output((std::istreambuf_iterator<char>(out_text)), {});
  ASSERT_EQ(rc, 0) << output;

  std::ifstream in(report_path);
  ASSERT_TRUE(in.good()) << output;
  const auto r = nlohmann::json::parse(in, nullptr, false);
  ASSERT_FALSE(r.is_discarded()) << "the JSON report does not parse";
  for (const char* key : {"run", "throughput", "latency", "drops", "store", "cpu", "memory"})
    ASSERT_TRUE(r.contains(key)) << key;

  EXPECT_EQ(r["run"]["stations"], 3);
  EXPECT_EQ(r["drops"]["clients_connected"], 2);
  EXPECT_EQ(r["drops"]["seq_gaps"], 0);
  EXPECT_EQ(r["drops"]["out_of_order"], 0);
  EXPECT_EQ(r["drops"]["unparsed"], 0);
  EXPECT_EQ(r["drops"]["clients_closed_early"], 0);
  EXPECT_GT(r["throughput"]["received_per_s"].get<double>(), 0.0);

  // Every fix the clients measured was matched to a simulator epoch, and the latencies are ordered.
  const auto& e2e = r["latency"]["end_to_end_ms"];
  EXPECT_GT(e2e["count"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(r["latency"]["unmatched"], 0);
  EXPECT_LE(e2e["p50"].get<double>(), e2e["p99"].get<double>());
  EXPECT_LE(e2e["p99"].get<double>(), e2e["max"].get<double>());
  EXPECT_GT(r["latency"]["service_internal_ms"]["count"].get<std::uint64_t>(), 0u);

  // What PostgreSQL holds, counted independently of the tool: three stations, no seq gap, and at
  // least every fix a client saw (the service stores before it stops).
  EXPECT_EQ(r["store"]["checked"], true);
  EXPECT_EQ(r["store"]["seq_gaps"], 0);
  pqxx::connection c(db.url());
  pqxx::nontransaction tx(c);
  const auto rows = tx.exec(
      "SELECT station, count(*), max(seq) - min(seq) + 1 FROM fixes GROUP BY station ORDER BY 1");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) {
    EXPECT_EQ(row[1].as<std::int64_t>(), row[2].as<std::int64_t>()) << row[0].as<std::string>();
    EXPECT_GT(row[1].as<std::int64_t>(), 0);
  }
  std::filesystem::remove_all(work);
}

}  // namespace

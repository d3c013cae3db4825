// report_command_test.cpp: `gyrorts report` (the built executable) against fixes stored in a
// scratch PostgreSQL database: the numbers, the formats, the plots, the passes and the exit codes.
#include "service/store/fix_writer.hpp"
#include "tests/analysis/first_principles.hpp"
#include "tests/analysis/synthetic_tracks.hpp"
#include "tests/analysis/xml_check.hpp"
#include "tests/store/test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

namespace gyrorts::testing {
namespace {

using namespace std::chrono_literals;

struct run_result {
  int exit = -1;
  std::string out, err;
  nlohmann::json json() const { return nlohmann::json::parse(out); }
};

run_result gyrorts(const std::vector<std::string>& args) {
  static int counter = 0;
  const auto err_path =
      std::filesystem::temp_directory_path() /
      ("analysis_report_err_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::string cmd = std::string("'") + GYRORTS_EXECUTABLE + "' report";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " 2>'" + err_path.string() + "'";
  run_result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed");
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_path);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  std::filesystem::remove(err_path);
  return r;
}

std::string point_arg(const geo::grid_point& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", p.northing, p.easting, p.height);
  return buf;
}

std::vector<service::fix> as_fixes(const static_track& t, const std::string& station,
                                   const std::string& target) {
  std::vector<service::fix> out;
  auto when = service::clock::time_point(std::chrono::seconds(1'700'000'000));
  std::int64_t seq = 0;
  for (const auto& p : t.positions) {
    service::fix f;
    f.station = station;
    f.target = target;
    f.setup_id = 1;
    f.seq = ++seq;
    f.measured_at = f.received_at = when;
    f.position = f.smoothed = p;
    f.covariance = {1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1e-6};
    out.push_back(f);
    when += 333ms;
  }
  return out;
}

// One scratch database for the suite: two static targets of station an-st-1, one of rts-1 (the
// paper config's station) and a shuttling shearer.
class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    db = new store_test::scratch_db();
    store_test::migrate(db->url());
    journal = new store_test::temp_dir();
    service::store::writer_options o;
    o.db_url = db->url();
    o.journal_dir = journal->path();
    o.srid = 4548;
    service::store::fix_writer w(o);
    a = new static_track(make_static_track(600, 50.0, 21));
    b = new static_track(make_static_track(450, 35.0, 22));
    b->truth.easting += 17.0;  // another target, further from the control point
    for (auto& p : b->positions) p.easting += 17.0;
    for (const auto& f : as_fixes(*a, "an-st-1", "an-t1")) w.submit(f);
    auto fb = as_fixes(*b, "an-st-1", "an-t2");
    for (auto& f : fb) f.seq += 1000;
    for (const auto& f : fb) w.submit(f);
    auto fc = as_fixes(*a, "rts-1", "an-t3");
    for (const auto& f : fc) w.submit(f);
    shearer = new track_builder();
    shearer->station = "an-st-2";
    shearer->run(0.05, 99.95, 0.1);
    shearer->run(99.85, 0.05, 0.1);
    shearer->run(0.15, 99.95, 0.1);
    for (const auto& f : shearer->fixes) w.submit(f);
    ASSERT_TRUE(w.wait_idle(30s));
  }
  static void TearDownTestSuite() {
    delete shearer;
    delete b;
    delete a;
    delete journal;
    delete db;
  }
  static inline store_test::scratch_db* db = nullptr;
  static inline store_test::temp_dir* journal = nullptr;
  static inline static_track *a = nullptr, *b = nullptr;
  static inline track_builder* shearer = nullptr;
};

void expect_matches(const nlohmann::json& j, const expected_tables& x, std::size_t n) {
  EXPECT_EQ(j.at("n").get<std::size_t>(), n);
  expect_relative(j.at("rmse_east"), x.rmse_east, "rmse_east");
  expect_relative(j.at("rmse_north"), x.rmse_north, "rmse_north");
  expect_relative(j.at("rmse_height"), x.rmse_height, "rmse_height");
  expect_relative(j.at("rmse_3d"), x.rmse_3d, "rmse_3d");
  expect_relative(j.at("relative_rmse"), x.relative_rmse, "relative_rmse");
  expect_relative(j.at("distance_from_control_point"), x.distance, "distance");
  expect_relative(j.at("ellipse").at("major"), x.major, "major");
  expect_relative(j.at("ellipse").at("minor"), x.minor, "minor");
  expect_relative(j.at("ellipse").at("phi_rad"), x.phi, "phi");
  expect_relative(j.at("gyro_error_arcsec"), x.gyro_arcsec, "gyro");
}

TEST_F(Report, OneTargetEqualsAComputationFromFirstPrinciples) {
  const auto r = gyrorts({"--db", db->url(), "--target", "an-t1", "--truth", point_arg(a->truth),
                          "--control-point", point_arg(a->control)});
  ASSERT_EQ(r.exit, 0) << r.err;
  expect_matches(r.json(), expected_from_first_principles(a->positions, a->truth, a->control),
                 a->positions.size());
  // One compact JSON document; --pretty indents the same document.
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1);
  const auto pretty =
      gyrorts({"--db", db->url(), "--target=an-t1", "--truth=" + point_arg(a->truth),
               "--control-point", point_arg(a->control), "--pretty"});
  ASSERT_EQ(pretty.exit, 0) << pretty.err;
  EXPECT_GT(std::count(pretty.out.begin(), pretty.out.end(), '\n'), 10);
  EXPECT_EQ(pretty.json(), r.json());
}

TEST_F(Report, TheTimeRangeSelectsTheFixes) {
  // Fixes 100..399 (333 ms apart from 1'700'000'000 s).
  const auto t0 = service::clock::time_point(std::chrono::seconds(1'700'000'000));
  const auto from = t0 + 100 * 333ms, to = t0 + 399 * 333ms;
  const auto iso = [](service::clock::time_point t) {
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch());
    const std::time_t s = static_cast<std::time_t>(us.count() / 1'000'000);
    std::tm tm{};
    gmtime_r(&s, &tm);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06lldZ", tm.tm_year + 1900,
                  tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                  static_cast<long long>(us.count() % 1'000'000));
    return std::string(buf);
  };
  const auto r =
      gyrorts({"--db", db->url(), "--target", "an-t1", "--truth", point_arg(a->truth),
               "--control-point", point_arg(a->control), "--from", iso(from), "--to", iso(to)});
  ASSERT_EQ(r.exit, 0) << r.err;
  const std::vector<geo::grid_point> part(a->positions.begin() + 100, a->positions.begin() + 400);
  expect_matches(r.json(), expected_from_first_principles(part, a->truth, a->control), 300);
}

TEST_F(Report, ATruthFileGivesEveryTargetAndThePlots) {
  const store_test::temp_dir dir;
  const auto csv = dir.path() / "truth.csv";
  std::ofstream(csv) << "target,northing,easting,height\n# two targets\nan-t1,"
                     << point_arg(a->truth) << "\nan-t2," << point_arg(b->truth) << "\n";
  const auto svg_dir = dir.path() / "svg";
  const auto r = gyrorts({"--db", db->url(), "--truth-file", csv.string(), "--control-point",
                          point_arg(a->control), "--svg", svg_dir.string()});
  ASSERT_EQ(r.exit, 0) << r.err;
  const auto j = r.json();
  ASSERT_EQ(j.at("targets").size(), 2u);
  EXPECT_EQ(j["targets"][0]["target"], "an-t1");
  expect_matches(j["targets"][1],
                 expected_from_first_principles(b->positions, b->truth, a->control),
                 b->positions.size());
  for (const char* name : {"errors.svg", "scatter.svg", "plan.svg"}) {
    std::ifstream in(svg_dir / name);
    std::stringstream s;
    s << in.rdbuf();
    const auto x = check_xml(s.str());
    EXPECT_TRUE(x.ok) << name << ": " << x.error;
  }
  // The simulator's GET /truth document works as a truth file too.
  const auto json_path = dir.path() / "truth.json";
  std::ofstream(json_path) << nlohmann::json{{"targets",
                                              {{{"id", "an-t2"},
                                                {"northing", b->truth.northing},
                                                {"easting", b->truth.easting},
                                                {"height", b->truth.height}}}}}
                                  .dump();
  const auto r2 = gyrorts({"--db", db->url(), "--truth-file", json_path.string(), "--target",
                           "an-t2", "--control-point", point_arg(a->control)});
  ASSERT_EQ(r2.exit, 0) << r2.err;
  expect_matches(r2.json(), expected_from_first_principles(b->positions, b->truth, a->control),
                 b->positions.size());
}

TEST_F(Report, TheConfigGivesTheStationsFirstControlPoint) {
  const std::string path = std::string(GYRORTS_SOURCE_DIR) + "/config/paper-2023.json";
  std::ifstream in(path);
  const auto doc = nlohmann::json::parse(in, nullptr, true, true);
  const auto& cp_id = doc["stations"][0]["control_points"][0];
  geo::grid_point cp{};
  for (const auto& c : doc["control_points"])
    if (c["id"] == cp_id) cp = {c["northing"], c["easting"], c["height"]};
  const auto r = gyrorts(
      {"--db", db->url(), "--target", "an-t3", "--truth", point_arg(a->truth), "--config", path});
  ASSERT_EQ(r.exit, 0) << r.err;
  expect_matches(r.json(), expected_from_first_principles(a->positions, a->truth, cp),
                 a->positions.size());
  // Named: the same point.
  const auto r2 = gyrorts({"--db", db->url(), "--target", "an-t3", "--truth", point_arg(a->truth),
                           "--config", path, "--control-point", cp_id.get<std::string>()});
  ASSERT_EQ(r2.exit, 0) << r2.err;
  EXPECT_EQ(r2.json()["distance_from_control_point"], r.json()["distance_from_control_point"]);
}

TEST_F(Report, TablesAndMarkdown) {
  const auto args = std::vector<std::string>{
      "--db",    db->url(),           "--target",        "an-t1",
      "--truth", point_arg(a->truth), "--control-point", point_arg(a->control)};
  auto table = args;
  table.insert(table.end(), {"--format", "table"});
  const auto r = gyrorts(table);
  ASSERT_EQ(r.exit, 0) << r.err;
  const auto x = expected_from_first_principles(a->positions, a->truth, a->control);
  char gyro[32];
  std::snprintf(gyro, sizeof gyro, "%.4f", x.gyro_arcsec);
  EXPECT_NE(r.out.find("Table 4"), std::string::npos);
  EXPECT_NE(r.out.find(gyro), std::string::npos) << r.out;
  auto md = args;
  md.insert(md.end(), {"--format", "markdown", "--paper",
                       std::string(GYRORTS_TEST_DATA_DIR) + "/paper-tables.csv"});
  const auto m = gyrorts(md);
  ASSERT_EQ(m.exit, 0) << m.err;
  EXPECT_NE(m.out.find("| an-t1 |"), std::string::npos) << m.out;
}

TEST_F(Report, PassesOfTheShearer) {
  const auto r = gyrorts({"--db", db->url(), "--target", shearer->target, "--passes"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const auto j = r.json();
  ASSERT_EQ(j.at("passes").size(), 3u);
  EXPECT_EQ(j["passes"][1]["direction"], -1);
  EXPECT_NEAR(j["passes"][0]["length"].get<double>(), 99.9, 1e-6);
  EXPECT_FALSE(j.contains("rmse_3d"));  // no truth, no accuracy
  const auto t = gyrorts({"--db", db->url(), "--target", shearer->target, "--passes", "--format",
                          "markdown", "--min-pass-length", "150"});
  ASSERT_EQ(t.exit, 0) << t.err;
  EXPECT_NE(t.out.find("no passes"), std::string::npos) << t.out;
}

TEST_F(Report, BadInputExitsTwoWithOneLine) {
  const std::string url = db->url();
  const std::string truth = point_arg(a->truth), cp = point_arg(a->control);
  const std::vector<std::vector<std::string>> bad{
      {"--db", url, "--target", "an-t1", "--truth", "1,2", "--control-point", cp},
      {"--db", url, "--target", "an-t1", "--truth", truth, "--control-point", cp, "--format",
       "xml"},
      {"--db", url, "--truth", truth, "--control-point", cp},
      {"--db", url, "--target", "an-t1", "--truth", truth},
      {"--db", url, "--target", "an-t1", "--truth", truth, "--control-point", cp, "--from", "x"},
      {"--db", url, "--target", "an-t1", "--truth", truth, "--control-point", cp, "--bogus"},
      {"--db", url, "--target", "an-t1"},
      {"--db", url, "--truth-file", "/nonexistent/truth.csv", "--control-point", cp},
      {"--db", url, "--target", "an-t1", "--truth", truth, "--control-point", "BS1"},
      {"--db", url, "--target", "an-t1", "--passes", "--min-pass-length", "-3"},
      {"--db", url, "--target", "an-t1", "--truth", truth, "--control-point", cp, "--truth"},
  };
  for (const auto& args : bad) {
    std::string joined;
    for (const auto& s : args) joined += s + " ";
    const auto r = gyrorts(args);
    EXPECT_EQ(r.exit, 2) << joined << r.err;
    // What is wrong on one line; after bad usage of the command line, the usage line.
    const auto lines = std::count(r.err.begin(), r.err.end(), '\n');
    EXPECT_TRUE(lines == 1 || lines == 2) << joined << r.err;
    if (lines == 2) {
      EXPECT_EQ(r.err.substr(r.err.find('\n') + 1, 22), "usage: gyrorts report ") << r.err;
    }
    EXPECT_EQ(r.err.rfind("gyrorts report: ", 0), 0u) << r.err;
    EXPECT_TRUE(r.out.empty()) << joined;
  }
}

TEST_F(Report, FailuresExitOne) {
  const auto none = gyrorts({"--db", db->url(), "--target", "an-nobody", "--truth",
                             point_arg(a->truth), "--control-point", point_arg(a->control)});
  EXPECT_EQ(none.exit, 1) << none.err;
  const auto down =
      gyrorts({"--db", "postgresql://127.0.0.1:1/none", "--target", "an-t1", "--truth",
               point_arg(a->truth), "--control-point", point_arg(a->control)});
  EXPECT_EQ(down.exit, 1) << down.err;
  EXPECT_EQ(std::count(down.err.begin(), down.err.end(), '\n'), 1) << down.err;
}

// an-t1: 600 fixes of an-st-1 333 ms apart (199.467 s), sigma 1 mm on each axis, no fused track.
TEST_F(Report, AvailabilityOfAStation) {
  const std::string url = db->url();
  auto r = gyrorts({"--db", url, "--availability", "--target", "an-t1"});
  ASSERT_EQ(r.exit, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["target"], "an-t1");
  EXPECT_NEAR(j["window_s"].get<double>(), 199.467, 1e-9);
  EXPECT_TRUE(j["fused"].is_null());
  ASSERT_EQ(j["stations"].size(), 1u);
  EXPECT_EQ(j["stations"][0]["source"], "an-st-1");
  EXPECT_EQ(j["stations"][0]["fixes"], 600);
  EXPECT_DOUBLE_EQ(j["stations"][0]["fraction"].get<double>(), 1.0);
  // Finer than the fixes: none qualifies, the whole window is one precision gap.
  r = gyrorts({"--db", url, "--availability", "--target", "an-t1", "--sigma-h", "0.0005"});
  ASSERT_EQ(r.exit, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["stations"][0]["fraction"].get<double>(), 0.0);
  EXPECT_EQ(j["stations"][0]["longest_gap"]["cause"], "precision");
  // Fixes 333 ms apart with 0.3 s allowed: 599 gaps, none of the window available.
  r = gyrorts({"--db", url, "--availability", "--target", "an-t1", "--max-interval", "0.3"});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["stations"][0]["gap_count"], 599);
  r = gyrorts({"--db", url, "--availability", "--target", "an-t1", "--format", "markdown"});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_NE(r.out.find("| an-st-1 | 600 | 600 | 100.00 |"), std::string::npos) << r.out;

  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--db", url, "--availability"},
           {"--db", url, "--availability", "--target", "an-t1", "--sigma-h", "0"},
           {"--db", url, "--availability", "--target", "an-t1", "--max-interval", "x"},
           {"--db", url, "--availability", "--target", "an-t1", "--passes"}}) {
    const auto b = gyrorts(bad);
    EXPECT_EQ(b.exit, 2) << b.err;
    EXPECT_EQ(b.err.rfind("gyrorts report: ", 0), 0u) << b.err;
  }
  EXPECT_EQ(gyrorts({"--db", url, "--availability", "--target", "an-nobody"}).exit, 1);
}

}  // namespace
}  // namespace gyrorts::testing

// cli_binaries_test.cpp: the built gyrorts, its subcommands, gyrorts-sim and gyrorts-load answer
// --help, -h and --version, refuse a bad flag in one wording, and take --flag=value.
#include "tests/badinput/program_run.hpp"

#include <gtest/gtest.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace gyrorts::cli {
namespace {

namespace fs = std::filesystem;
using badinput::program_result;

// One program as a user types it: the executable and the words before the options.
struct program {
  std::string shown;  // "gyrorts serve"
  std::vector<std::string> argv;
};

std::vector<program> programs() {
  std::vector<program> out{{"gyrorts", {GYRORTS_PATH}},
                           {"gyrorts-sim", {GYRORTS_SIM_PATH}},
                           {"gyrorts-load", {GYRORTS_LOAD_PATH}}};
  for (const char* sub : {"serve", "version", "geo", "migrate", "geocom", "report"})
    out.push_back({std::string("gyrorts ") + sub, {GYRORTS_PATH, sub}});
  for (const char* sub : {"convergence", "ellipse-gyro"})
    out.push_back({std::string("gyrorts geo ") + sub, {GYRORTS_PATH, "geo", sub}});
  return out;
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("gyrorts-cli-test-" + std::to_string(getpid())) / name;
}

program_result run(const program& p, const std::vector<std::string>& args,
                   const std::string& where = "run") {
  auto argv = p.argv;
  argv.insert(argv.end(), args.begin(), args.end());
  return badinput::run_program(argv, scratch(where));
}

program_result run(const std::vector<std::string>& argv, const std::string& where = "run") {
  return badinput::run_program(argv, scratch(where));
}

// The first line of `text` and the rest.
std::pair<std::string, std::string> split_first_line(const std::string& text) {
  const auto nl = text.find('\n');
  if (nl == std::string::npos) return {text, ""};
  return {text.substr(0, nl), text.substr(nl + 1)};
}

std::string project_version() {
  return GYRORTS_PROJECT_VERSION;
}

TEST(CliBinaries, HelpOnStdoutExitZero) {
  for (const auto& p : programs()) {
    for (const char* flag : {"--help", "-h"}) {
      const auto r = run(p, {flag});
      EXPECT_EQ(r.status, 0) << p.shown << " " << flag << ": " << r.err;
      EXPECT_EQ(r.out.rfind("usage: " + p.shown, 0), 0u) << p.shown << " " << flag << ": " << r.out;
      EXPECT_TRUE(r.err.empty()) << p.shown << " " << flag << ": " << r.err;
    }
  }
}

TEST(CliBinaries, VersionAndCommitExitZero) {
  const std::regex line(
      R"(^(gyrorts|gyrorts-sim|gyrorts-load) ([0-9.]+) \(commit ([0-9a-f]{7,40}|unknown)\)\n$)");
  for (const auto& p : programs()) {
    const auto r = run(p, {"--version"});
    EXPECT_EQ(r.status, 0) << p.shown << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << p.shown << ": " << r.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_match(r.out, m, line)) << p.shown << ": " << r.out;
    const std::string binary = fs::path(p.argv.front()).filename().string();
    EXPECT_EQ(m[1].str(), binary) << p.shown;
    EXPECT_EQ(m[2].str(), project_version()) << p.shown;
    // Built from a git checkout: the commit is one of the repository's (HEAD may have moved on).
    if (fs::exists(fs::path(GYRORTS_SOURCE_DIR) / ".git")) {
      ASSERT_NE(m[3].str(), "unknown") << p.shown;
      const auto known = run(
          {"/usr/bin/git", "-C", GYRORTS_SOURCE_DIR, "cat-file", "-e", m[3].str() + "^{commit}"});
      EXPECT_EQ(known.status, 0) << p.shown << ": " << m[3].str() << " " << known.err;
    }
  }
  const auto sub = run({GYRORTS_PATH, "version"});
  const auto flag = run({GYRORTS_PATH, "--version"});
  EXPECT_EQ(sub.status, 0);
  EXPECT_EQ(sub.out, flag.out);
}

TEST(CliBinaries, UnknownOptionOneWordingThenUsageExitTwo) {
  for (const auto& p : programs()) {
    const auto r = run(p, {"--frob"});
    EXPECT_EQ(r.status, 2) << p.shown << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << p.shown << ": " << r.out;
    const auto [first, rest] = split_first_line(r.err);
    EXPECT_EQ(first, p.shown + ": unknown option '--frob'") << r.err;
    EXPECT_EQ(rest.rfind("usage: " + p.shown, 0), 0u) << p.shown << ": " << r.err;
    EXPECT_EQ(std::count(rest.begin(), rest.end(), '\n'), 1) << p.shown << ": " << r.err;
    // The same with a value attached.
    const auto eq = run(p, {"--frob=1"});
    EXPECT_EQ(eq.status, 2) << p.shown;
    EXPECT_EQ(split_first_line(eq.err).first, p.shown + ": unknown option '--frob'") << eq.err;
  }
  const auto top = run({GYRORTS_PATH, "frob"});
  EXPECT_EQ(top.status, 2);
  EXPECT_EQ(top.err, "gyrorts: unknown command 'frob'\nusage: gyrorts COMMAND [ARGS...]\n");
  const auto none = run({GYRORTS_PATH});
  EXPECT_EQ(none.status, 2);
  EXPECT_EQ(none.err.rfind("usage: gyrorts COMMAND", 0), 0u) << none.err;
}

TEST(CliBinaries, MissingValueIsBadUsage) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{GYRORTS_PATH, "serve", "--config"},
       "gyrorts serve: option '--config' needs a value (FILE)"},
      {{GYRORTS_PATH, "serve", "--config", "--check"},
       "gyrorts serve: option '--config' needs a value (FILE)"},
      {{GYRORTS_PATH, "geocom", "--connect"},
       "gyrorts geocom: option '--connect' needs a value (HOST:PORT)"},
      {{GYRORTS_PATH, "migrate", "--db"}, "gyrorts migrate: option '--db' needs a value (URL)"},
      {{GYRORTS_PATH, "report", "--target"},
       "gyrorts report: option '--target' needs a value (ID)"},
      {{GYRORTS_PATH, "geo", "convergence", "--lat"},
       "gyrorts geo convergence: option '--lat' needs a value (DEG)"},
      {{GYRORTS_SIM_PATH, "--scene"}, "gyrorts-sim: option '--scene' needs a value (FILE)"},
      {{GYRORTS_LOAD_PATH, "--stations"}, "gyrorts-load: option '--stations' needs a value (N)"},
  };
  for (const auto& [argv, message] : cases) {
    const auto r = run(argv);
    EXPECT_EQ(r.status, 2) << message << ": " << r.err;
    EXPECT_EQ(split_first_line(r.err).first, message) << r.err;
    EXPECT_EQ(split_first_line(r.err).second.rfind("usage: ", 0), 0u) << r.err;
  }
}

TEST(CliBinaries, FlagEqualsValueWorksLikeTwoWords) {
  // geo: the same document either way, compact on one line; --pretty indents it.
  const auto spaced = run({GYRORTS_PATH, "geo", "convergence", "--lat", "34.5", "--lon", "117.3"});
  const auto joined = run({GYRORTS_PATH, "geo", "convergence", "--lat=34.5", "--lon=117.3"});
  EXPECT_EQ(spaced.status, 0) << spaced.err;
  EXPECT_EQ(joined.status, 0) << joined.err;
  EXPECT_EQ(joined.out, spaced.out);
  EXPECT_EQ(std::count(joined.out.begin(), joined.out.end(), '\n'), 1) << joined.out;
  const auto pretty =
      run({GYRORTS_PATH, "geo", "convergence", "--lat=34.5", "--lon=117.3", "--pretty"});
  EXPECT_EQ(pretty.status, 0) << pretty.err;
  EXPECT_GT(std::count(pretty.out.begin(), pretty.out.end(), '\n'), 3) << pretty.out;
  EXPECT_EQ(nlohmann::json::parse(pretty.out), nlohmann::json::parse(spaced.out));

  // serve --check with every option as --flag=value.
  const std::string config = GYRORTS_SOURCE_DIR "/tests/badinput/full_config.json";
  const auto check = run({GYRORTS_PATH, "serve", "--check", "--config=" + config, "--threads=4",
                          "--listen=127.0.0.1:0", "--instrument=face-1=127.0.0.1:7300"});
  EXPECT_EQ(check.status, 0) << check.err;
  const auto threads = run({GYRORTS_PATH, "serve", "--check", "--config=" + config, "--threads=0"});
  EXPECT_EQ(threads.status, 2);
  EXPECT_EQ(split_first_line(threads.err).first,
            "gyrorts serve: option '--threads': expected an integer 1..64, got '0'")
      << threads.err;

  // The simulator and the load tool read the value after '=' (and name it when it is wrong).
  const auto seed = run({GYRORTS_SIM_PATH, "--scene=x.json", "--listen=127.0.0.1:0", "--seed=abc"});
  EXPECT_EQ(seed.status, 2);
  EXPECT_EQ(split_first_line(seed.err).first,
            "gyrorts-sim: option '--seed': expected a non-negative integer, got 'abc'")
      << seed.err;
  const auto scene =
      run({GYRORTS_SIM_PATH, "--scene=/nonexistent/scene.json", "--listen=127.0.0.1:0"});
  EXPECT_EQ(scene.status, 2);
  EXPECT_NE(scene.err.find("/nonexistent/scene.json"), std::string::npos) << scene.err;
  const auto stations = run({GYRORTS_LOAD_PATH, "--stations=0"});
  EXPECT_EQ(stations.status, 2);
  EXPECT_EQ(split_first_line(stations.err).first,
            "gyrorts-load: option '--stations': bad value '0'")
      << stations.err;
}

// A switch given a value, and an option given twice, are bad usage.
TEST(CliBinaries, SwitchWithValueAndRepeatsAreBadUsage) {
  const std::string config = GYRORTS_SOURCE_DIR "/tests/badinput/full_config.json";
  const auto sw = run({GYRORTS_PATH, "serve", "--check=yes", "--config", config});
  EXPECT_EQ(sw.status, 2);
  EXPECT_EQ(split_first_line(sw.err).first, "gyrorts serve: option '--check' takes no value");
  const auto twice = run({GYRORTS_PATH, "serve", "--config", config, "--config", config});
  EXPECT_EQ(twice.status, 2);
  EXPECT_EQ(split_first_line(twice.err).first, "gyrorts serve: option '--config' given twice");
}

// serve --check refuses exactly what serve refuses: a host name that resolves to an address of
// this machine is accepted by both, an address that is not this machine's refused by both.
TEST(CliBinaries, ServeCheckAndServeAgreeOnTheListenAddress) {
  const std::string config = GYRORTS_SOURCE_DIR "/tests/badinput/full_config.json";
  const auto named =
      run({GYRORTS_PATH, "serve", "--check", "--config", config, "--listen", "localhost:0"});
  EXPECT_EQ(named.status, 0) << named.err;
  // 192.0.2.1 is TEST-NET-1 (RFC 5737): never an address of this machine.
  const std::vector<std::string> foreign{"--config", config, "--listen", "192.0.2.1:8080"};
  auto check_argv = std::vector<std::string>{GYRORTS_PATH, "serve", "--check"};
  check_argv.insert(check_argv.end(), foreign.begin(), foreign.end());
  auto serve_argv = std::vector<std::string>{GYRORTS_PATH, "serve"};
  serve_argv.insert(serve_argv.end(), foreign.begin(), foreign.end());
  const auto checked = run(check_argv, "check");
  const auto served = run(serve_argv, "serve");
  EXPECT_EQ(checked.status, 2) << checked.err;
  EXPECT_EQ(served.status, 2) << served.err;
  EXPECT_NE(checked.err.find("/api/listen"), std::string::npos) << checked.err;
  EXPECT_NE(checked.err.find("192.0.2.1"), std::string::npos) << checked.err;
  EXPECT_EQ(checked.err, served.err);
  EXPECT_TRUE(served.out.empty()) << served.out;
  const auto unresolved = run({GYRORTS_PATH, "serve", "--check", "--config", config, "--listen",
                               "no-such-host.invalid:8080"});
  EXPECT_EQ(unresolved.status, 2);
  EXPECT_NE(unresolved.err.find("cannot resolve the host 'no-such-host.invalid'"),
            std::string::npos)
      << unresolved.err;
}

// A config file's relative paths name folders beside it, wherever serve is started; --journal on
// the command line is relative to the working directory and wins over the file.
TEST(CliBinaries, RelativePathsInTheConfigAreBesideTheConfigFile) {
  std::ifstream in(GYRORTS_SOURCE_DIR "/tests/badinput/full_config.json");
  auto doc = nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/true);
  doc["database"]["journal_dir"] = "journal";
  doc["database"].erase("url");
  doc.erase("mqtt");  // its CA file is another test's; no broker is needed here
  const fs::path site = scratch("relative") / "site";
  fs::create_directories(site);
  const fs::path config = site / "gyrorts.json";
  std::ofstream(config) << doc.dump(2);
  const fs::path beside = fs::absolute(site / "journal").lexically_normal();

  const auto checked = run({GYRORTS_PATH, "serve", "--check", "--config", config.string()});
  EXPECT_EQ(checked.status, 0) << checked.err;
  EXPECT_NE(checked.out.find("journal in " + beside.string() + "\n"), std::string::npos)
      << checked.out;
  const auto flagged =
      run({GYRORTS_PATH, "serve", "--check", "--config", config.string(), "--journal", "here/j"});
  EXPECT_EQ(flagged.status, 0) << flagged.err;
  const fs::path from_cwd = (fs::current_path() / "here/j").lexically_normal();
  EXPECT_NE(flagged.out.find("journal in " + from_cwd.string() + "\n"), std::string::npos)
      << flagged.out;

  // serve itself journals there and says so at start.
  const auto served = badinput::run_program(
      {GYRORTS_PATH, "serve", "--config", config.string(), "--listen", "127.0.0.1:0"},
      scratch("relative-serve"), /*ready=*/true);
  EXPECT_TRUE(served.stopped_ready) << served.err;
  EXPECT_EQ(served.status, 0) << served.err;
  EXPECT_NE(served.err.find("gyrorts serve: journal in " + beside.string() + "\n"),
            std::string::npos)
      << served.err;
  EXPECT_TRUE(fs::is_directory(beside));
  EXPECT_FALSE(fs::exists(fs::current_path() / "journal"));
}

// Anonymous reads are for a dashboard on the same machine: on an address beyond loopback serve
// refuses them unless the config allows them there explicitly.
TEST(CliBinaries, AnonymousReadsBeyondLoopbackNeedTheirOwnKey) {
  std::ifstream in(GYRORTS_SOURCE_DIR "/tests/badinput/full_config.json");
  auto doc = nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/true);
  doc["api"]["allow_anonymous_reads"] = true;
  const fs::path folder = scratch("anonymous");
  fs::create_directories(folder);
  const auto check = [&](const std::string& listen, bool beyond) {
    doc["api"]["anonymous_reads_beyond_loopback"] = beyond;
    const fs::path config = folder / ("gyrorts-" + std::to_string(beyond) + ".json");
    std::ofstream(config) << doc.dump(2);
    return run({GYRORTS_PATH, "serve", "--check", "--config", config.string(), "--listen", listen},
               "anonymous-run");
  };
  for (const char* loopback : {"127.0.0.1:0", "127.0.0.2:0"}) {
    const auto r = check(loopback, false);
    EXPECT_EQ(r.status, 0) << loopback << ": " << r.err;
  }
  for (const char* everywhere : {"0.0.0.0:0"}) {
    const auto refused = check(everywhere, false);
    EXPECT_EQ(refused.status, 2) << everywhere;
    EXPECT_NE(refused.err.find("/api/allow_anonymous_reads"), std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find("/api/anonymous_reads_beyond_loopback"), std::string::npos)
        << refused.err;
    const auto allowed = check(everywhere, true);
    EXPECT_EQ(allowed.status, 0) << everywhere << ": " << allowed.err;
  }
}

// A station without a gyro orients from control points: with a single one it cannot, and serve
// refuses to start, naming the station and the keys.
TEST(CliBinaries, AStationWithoutGyroAndOneControlPointIsRefusedAtStart) {
  std::ifstream in(GYRORTS_SOURCE_DIR "/config/demo-face.json");
  auto doc = nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/true);
  ASSERT_EQ(doc["stations"][0]["control_points"].size(), 1u);
  doc["stations"][0]["gyro"] = "none";
  const fs::path folder = scratch("no-gyro");
  fs::create_directories(folder);
  const fs::path config = folder / "gyrorts.json";
  std::ofstream(config) << doc.dump(2);
  for (const bool check : {true, false}) {
    std::vector<std::string> argv{GYRORTS_PATH, "serve"};
    if (check) argv.emplace_back("--check");
    for (const char* a : {"--config", config.c_str(), "--listen", "127.0.0.1:0"})
      argv.emplace_back(a);
    const auto r = run(argv, check ? "no-gyro-check" : "no-gyro-serve");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("/stations/0/control_points"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("station \"face-1\" has no gyro (/stations/0/gyro is \"none\")"),
              std::string::npos)
        << r.err;
  }
}

// --instrument takes a serial line as well as a TCP peer, validated like the file's keys.
TEST(CliBinaries, AnInstrumentOnASerialLineFromTheCommandLine) {
  const std::string config = GYRORTS_SOURCE_DIR "/tests/badinput/full_config.json";
  const auto check = [&](const std::string& value) {
    return run(
        {GYRORTS_PATH, "serve", "--check", "--config", config, "--instrument", "face-1=" + value});
  };
  for (const char* good : {"serial:/dev/ttyUSB0", "serial:/dev/ttyUSB0@9600", "127.0.0.1:7201"}) {
    const auto r = check(good);
    EXPECT_EQ(r.status, 0) << good << ": " << r.err;
    EXPECT_NE(r.out.find("configuration ok"), std::string::npos) << good << ": " << r.out;
  }
  const std::pair<const char*, const char*> bad[] = {
      {"serial:", "--instrument/device"},
      {"serial:@9600", "--instrument/device"},
      {"serial:/dev/ttyUSB0@12", "--instrument/baud"},
      {"serial:/dev/ttyUSB0@fast", "--instrument/baud"},
      {"serial:/dev/ttyUSB0@", "--instrument/baud"},
      {"127.0.0.1:0", "--instrument/port"},
  };
  for (const auto& [value, key] : bad) {
    const auto r = check(value);
    EXPECT_EQ(r.status, 2) << value;
    EXPECT_NE(r.err.find(key), std::string::npos) << value << ": " << r.err;
  }
}

// The operation failing is exit 1: no instrument, no database.
TEST(CliBinaries, FailedOperationExitsOne) {
  std::uint16_t port = 0;
  {
    boost::asio::io_context io;
    boost::asio::ip::tcp::acceptor a(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
    port = a.local_endpoint().port();
  }
  const std::string closed = "127.0.0.1:" + std::to_string(port);
  const auto geocom =
      run({GYRORTS_PATH, "geocom", "--connect=" + closed, "--timeout=500", "COM_NullProc"});
  EXPECT_EQ(geocom.status, 1) << geocom.err;
  EXPECT_TRUE(geocom.out.empty());
  EXPECT_EQ(geocom.err.rfind("gyrorts geocom: no reply", 0), 0u) << geocom.err;
  const std::string db = "--db=postgresql://127.0.0.1:" + std::to_string(port) + "/none";
  const auto migrate = run({GYRORTS_PATH, "migrate", db});
  EXPECT_EQ(migrate.status, 1) << migrate.err;
  const auto report = run({GYRORTS_PATH, "report", db, "--target=t", "--passes"});
  EXPECT_EQ(report.status, 1) << report.err;
  EXPECT_EQ(report.err.rfind("gyrorts report: database", 0), 0u) << report.err;
}

}  // namespace
}  // namespace gyrorts::cli

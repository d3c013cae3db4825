// options_test.cpp: the shared command-line parser, without processes.
#include "drivers/cli/options.hpp"

#include <gtest/gtest.h>

#include <array>
#include <sstream>
#include <string>
#include <vector>

namespace gyrorts::cli {
namespace {

constexpr std::array<option, 4> known{{
    {"--config", "FILE"},
    {"--check", ""},
    {"--instrument", "SPEC", true},
    {"--threads", "N"},
}};

parsed_args run(std::vector<std::string> args, bool positionals = false) {
  return parse(std::span<const std::string>(args), known, positionals);
}

std::string error_of(std::vector<std::string> args, bool positionals = false) {
  try {
    run(std::move(args), positionals);
  } catch (const usage_error& e) {
    return e.what();
  }
  return "";
}

TEST(CliOptions, ValuesBothSpellingsSwitchesAndRepeats) {
  const auto p = run({"--config", "a.json", "--check", "--instrument=s1=h:1", "--instrument",
                      "s2=h:2", "--threads=4"});
  EXPECT_EQ(p.get("--config"), "a.json");
  EXPECT_TRUE(p.has("--check"));
  EXPECT_EQ(p.get("--check"), "");
  EXPECT_EQ(p.all("--instrument"), (std::vector<std::string>{"s1=h:1", "s2=h:2"}));
  EXPECT_EQ(p.get("--threads"), "4");
  EXPECT_FALSE(p.has("--nothing"));
  EXPECT_FALSE(p.help);
  EXPECT_FALSE(p.version);
  // An empty value after '=' is a value; a value may contain '='.
  EXPECT_EQ(run({"--config="}).get("--config"), "");
  EXPECT_EQ(run({"--config=a=b"}).get("--config"), "a=b");
}

TEST(CliOptions, ErrorsNameTheOption) {
  EXPECT_EQ(error_of({"--frob"}), "unknown option '--frob'");
  EXPECT_EQ(error_of({"--frob=1"}), "unknown option '--frob'");
  EXPECT_EQ(error_of({"--config"}), "option '--config' needs a value (FILE)");
  EXPECT_EQ(error_of({"--config", "--check"}), "option '--config' needs a value (FILE)");
  EXPECT_EQ(error_of({"--check=yes"}), "option '--check' takes no value");
  EXPECT_EQ(error_of({"--config", "a", "--config", "b"}), "option '--config' given twice");
  EXPECT_EQ(error_of({"stray"}), "unexpected argument 'stray'");
  EXPECT_EQ(error_of({"-x"}), "unexpected argument '-x'");
  EXPECT_EQ(error_of({"--", "x"}), "unexpected argument 'x'");
}

TEST(CliOptions, HelpAndVersionWinOverEverythingBeforeDoubleDash) {
  EXPECT_TRUE(run({"--help"}).help);
  EXPECT_TRUE(run({"-h"}).help);
  EXPECT_TRUE(run({"--frob", "--help"}).help);
  EXPECT_TRUE(run({"--version"}).version);
  EXPECT_FALSE(run({"--version"}).help);
  const auto after = run({"--", "--help"}, true);
  EXPECT_FALSE(after.help);
  EXPECT_EQ(after.positionals, std::vector<std::string>{"--help"});
}

TEST(CliOptions, PositionalsWhenAllowed) {
  const auto p = run({"NAME", "--check", "-0.5", "--", "--raw"}, true);
  EXPECT_EQ(p.positionals, (std::vector<std::string>{"NAME", "-0.5", "--raw"}));
  EXPECT_TRUE(p.has("--check"));
  // A value that looks like a negative number is a value.
  EXPECT_EQ(run({"--threads", "-3"}).get("--threads"), "-3");
}

TEST(CliOptions, CharArgvAsStrings) {
  std::string a = "--config", b = "x.json";
  std::array<char*, 2> argv{a.data(), b.data()};
  EXPECT_EQ(parse(std::span<char* const>(argv), known).get("--config"), "x.json");
}

TEST(CliOptions, Numbers) {
  EXPECT_DOUBLE_EQ(to_double("--lat", "-33.25"), -33.25);
  EXPECT_THROW(to_double("--lat", "abc"), usage_error);
  EXPECT_THROW(to_double("--lat", "1e999"), usage_error);
  EXPECT_THROW(to_double("--lat", ""), usage_error);
  EXPECT_EQ(to_integer("--threads", "64", 1, 64), 64);
  EXPECT_THROW(to_integer("--threads", "65", 1, 64), usage_error);
  EXPECT_THROW(to_integer("--threads", "0", 1, 64), usage_error);
  EXPECT_THROW(to_integer("--threads", "4x", 1, 64), usage_error);
  EXPECT_THROW(to_integer("--threads", "99999999999999999999", 1, 64), usage_error);
  try {
    to_integer("--threads", "abc", 1, 64);
    FAIL();
  } catch (const usage_error& e) {
    EXPECT_EQ(std::string(e.what()), "option '--threads': expected an integer 1..64, got 'abc'");
  }
}

TEST(CliOptions, UsageErrorReport) {
  std::ostringstream err;
  EXPECT_EQ(report_usage_error(err, "gyrorts serve", "unknown option '--frob'",
                               first_line("usage: gyrorts serve --config FILE\n  more\n")),
            2);
  EXPECT_EQ(err.str(),
            "gyrorts serve: unknown option '--frob'\nusage: gyrorts serve --config FILE\n");
  EXPECT_EQ(first_line("one line"), "one line");
}

}  // namespace
}  // namespace gyrorts::cli

// options.hpp: the command-line parser shared by gyrorts, gyrorts-sim and gyrorts-load (pure).
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gyrorts::cli {

// Exit codes of every program: done, the operation failed, bad usage or bad input.
inline constexpr int exit_ok = 0;
inline constexpr int exit_failed = 1;
inline constexpr int exit_usage = 2;

// One option a program knows. An option with a value_name takes a value (`--name VALUE` or
// `--name=VALUE`); one without is a switch.
struct option {
  std::string_view name;        // "--config"
  std::string_view value_name;  // "FILE"; empty for a switch
  bool repeatable = false;      // may be given more than once (values kept in order)
};

// Bad usage: the message says what is wrong, without the program's name.
struct usage_error : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct parsed_args {
  std::vector<std::pair<std::string, std::string>> values;  // options in order ("" for switches)
  std::vector<std::string> positionals;
  bool help = false;     // --help or -h was given
  bool version = false;  // --version was given

  bool has(std::string_view name) const;
  // The value of an option given at most once.
  std::optional<std::string> get(std::string_view name) const;
  std::vector<std::string> all(std::string_view name) const;
};

// Parses `args` (the program's arguments, without its name). --help, -h and --version are always
// known; when one of them appears (before `--`) nothing else is checked. A value may not start
// with "--" unless given as --name=VALUE. Everything after `--` is positional. Throws usage_error.
parsed_args parse(std::span<const std::string> args, std::span<const option> options,
                  bool allow_positionals = false);
parsed_args parse(std::span<char* const> args, std::span<const option> options,
                  bool allow_positionals = false);

// Value conversions for option `name`; they throw usage_error naming the option.
double to_double(std::string_view name, std::string_view text);
std::int64_t to_integer(std::string_view name, std::string_view text, std::int64_t min,
                        std::int64_t max);

// Writes "PROGRAM: MESSAGE\nUSAGE_LINE\n" (the usage line starts with "usage: ") and returns
// exit_usage.
int report_usage_error(std::ostream& err, std::string_view program, std::string_view message,
                       std::string_view usage_line);

// The first line of a usage text.
std::string_view first_line(std::string_view text);

}  // namespace gyrorts::cli

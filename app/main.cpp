// main.cpp: the `gyrorts` executable: dispatches to the subcommand named by the first argument.
#include "app/cli/command.hpp"
#include "drivers/cli/options.hpp"
#include "drivers/cli/version.hpp"

#include <algorithm>
#include <iostream>
#include <span>
#include <string_view>

namespace {

constexpr std::string_view usage_line = "usage: gyrorts COMMAND [ARGS...]";

void usage(std::ostream& out) {
  out << usage_line << "\n\ncommands:\n";
  for (const auto& c : gyrorts::cli::commands()) out << "  " << c.name << "\t" << c.summary << "\n";
  out << "\n'gyrorts COMMAND --help' describes a command; 'gyrorts --version' prints the version.\n"
         "Exit: 0 done, 1 the operation failed, 2 bad usage or bad input.\n";
}

// --version anywhere before `--` answers for every subcommand.
bool asks_version(std::span<char* const> args) {
  for (const std::string_view a : args) {
    if (a == "--") return false;
    if (a == "--version") return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const std::span<char* const> all(argv, static_cast<std::size_t>(argc));
  if (all.size() < 2) {
    usage(std::cerr);
    return gyrorts::cli::exit_usage;
  }
  const std::string_view name = all[1];
  if (name == "help" || name == "--help" || name == "-h") {
    usage(std::cout);
    return 0;
  }
  if (name == "--version") {
    std::cout << gyrorts::build::version_line("gyrorts") << "\n";
    return 0;
  }
  if (name.starts_with("-"))
    return gyrorts::cli::report_usage_error(
        std::cerr, "gyrorts",
        "unknown option '" + std::string(name.substr(0, name.find('='))) + "'", usage_line);
  for (const auto& c : gyrorts::cli::commands()) {
    if (c.name == name) {
      if (asks_version(all.subspan(2))) {
        std::cout << gyrorts::build::version_line("gyrorts") << "\n";
        return 0;
      }
      try {
        return c.run(all.subspan(2));
      } catch (const std::exception& e) {
        std::cerr << "gyrorts " << name << ": " << e.what() << "\n";
        return gyrorts::cli::exit_failed;
      }
    }
  }
  return gyrorts::cli::report_usage_error(
      std::cerr, "gyrorts", "unknown command '" + std::string(name) + "'", usage_line);
}

// version_command.cpp: `gyrorts version`: the version and git commit (as `gyrorts --version`).
#include "app/cli/command.hpp"
#include "drivers/cli/options.hpp"
#include "drivers/cli/version.hpp"

#include <iostream>

namespace gyrorts::cli {

int version_command(std::span<char* const> args) {
  constexpr std::string_view usage_text =
      "usage: gyrorts version\n  Prints the version and the git commit of this build.\n";
  try {
    if (parse(args, {}).help) {
      std::cout << usage_text;
      return exit_ok;
    }
  } catch (const usage_error& e) {
    return report_usage_error(std::cerr, "gyrorts version", e.what(), first_line(usage_text));
  }
  std::cout << build::version_line("gyrorts") << "\n";
  return exit_ok;
}

}  // namespace gyrorts::cli

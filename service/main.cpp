// main.cpp: the `gyrorts` executable: dispatches to the subcommand named by the first argument.
#include "service/cli/command.hpp"

#include <iostream>
#include <span>
#include <string_view>

namespace {

void usage(std::ostream& out) {
  out << "usage: gyrorts COMMAND [ARGS...]\n\ncommands:\n";
  for (const auto& c : gyrorts::cli::commands()) out << "  " << c.name << "\t" << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::span<char* const> all(argv, static_cast<std::size_t>(argc));
  if (all.size() < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string_view name = all[1];
  if (name == "help" || name == "--help" || name == "-h") {
    usage(std::cout);
    return 0;
  }
  for (const auto& c : gyrorts::cli::commands()) {
    if (c.name == name) {
      try {
        return c.run(all.subspan(2));
      } catch (const std::exception& e) {
        std::cerr << "gyrorts " << name << ": " << e.what() << "\n";
        return 1;
      }
    }
  }
  std::cerr << "gyrorts: unknown command '" << name << "'\n";
  usage(std::cerr);
  return 2;
}

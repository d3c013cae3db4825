// command.hpp: the signature of a `gyrorts` subcommand and the table that main dispatches over.
#pragma once

#include <span>
#include <string_view>

namespace gyrorts::cli {

// A subcommand gets its own arguments (after its name) and returns the process exit code:
// 0 success, 1 the operation failed, 2 bad usage or bad input.
using command_fn = int (*)(std::span<char* const> args);

struct command {
  std::string_view name;
  std::string_view summary;
  command_fn run;
};

std::span<const command> commands();

}  // namespace gyrorts::cli

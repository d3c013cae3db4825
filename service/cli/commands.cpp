// commands.cpp: the table of `gyrorts` subcommands (each implemented in its own *_command.cpp).
#include "service/cli/command.hpp"

#include <array>

namespace gyrorts::cli {

// Add one line per subcommand; declare its function here.
int version_command(std::span<char* const> args);
int geo_command(std::span<char* const> args);

std::span<const command> commands() {
  static const std::array table{
      command{"version", "print the version", version_command},
      command{"geo", "meridian convergence and scale, gyro error (geo help)", geo_command},
  };
  return table;
}

}  // namespace gyrorts::cli

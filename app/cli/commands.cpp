// commands.cpp: the table of `gyrorts` subcommands (each implemented in its own *_command.cpp).
#include "app/cli/command.hpp"

#include <array>

namespace gyrorts::cli {

// Add one line per subcommand; declare its function here.
int version_command(std::span<char* const> args);
int geo_command(std::span<char* const> args);
int migrate_command(std::span<char* const> args);
int serve_command(std::span<char* const> args);
int geocom_command(std::span<char* const> args);
int report_command(std::span<char* const> args);
int gyro_calibrations_command(std::span<char* const> args);

std::span<const command> commands() {
  static const std::array table{
      command{"serve", "run the service (--config FILE)", serve_command},
      command{"version", "print the version", version_command},
      command{"geo", "meridian convergence and scale, gyro error (geo --help)", geo_command},
      command{"migrate", "apply the database migrations (--db URL)", migrate_command},
      command{"geocom", "send one GeoCOM request, print the reply as JSON (--connect HOST:PORT)",
              geocom_command},
      command{"report", "the paper's Tables 2-4, passes and SVG plots of stored tracks",
              report_command},
      command{"gyro-calibrations", "list the stored gyro calibrations as JSON (--db URL)",
              gyro_calibrations_command},
  };
  return table;
}

}  // namespace gyrorts::cli

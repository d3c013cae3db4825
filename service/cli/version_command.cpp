// version_command.cpp: `gyrorts version`.
#include "service/cli/command.hpp"

#include <iostream>

namespace gyrorts::cli {

int version_command(std::span<char* const> /*args*/) {
  std::cout << "gyrorts " << GYRORTS_VERSION << "\n";
  return 0;
}

}  // namespace gyrorts::cli

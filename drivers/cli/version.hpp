// version.hpp: the version and git commit of this build (defined in a file generated at build
// time).
#pragma once

#include <string>
#include <string_view>

namespace gyrorts::build {

std::string_view version();  // the project's version, e.g. "0.1.0"
std::string_view commit();   // the abbreviated git commit, or "unknown" without a git checkout

// "PROGRAM VERSION (commit COMMIT)", what --version prints.
inline std::string version_line(std::string_view program) {
  return std::string(program) + " " + std::string(version()) + " (commit " + std::string(commit()) +
         ")";
}

}  // namespace gyrorts::build

// own_cluster.hpp: a PostgreSQL cluster of a test's own (scripts/pg), to stop and start under a
// running service.
#pragma once

#include "tests/e2e/e2e_process.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace gyrorts::e2e {

// `scripts/pg VERB DIR` (GYRORTS_PG_SCRIPT, set by scripts/test); its standard output, trimmed.
inline std::string pg(const std::string& verb, const std::string& dir) {
  const auto script = env("GYRORTS_PG_SCRIPT");
  if (script.empty()) throw std::runtime_error("GYRORTS_PG_SCRIPT must be set (scripts/test)");
  const auto command = "bash '" + script + "' " + verb + " '" + dir + "' 2>/dev/null";
  FILE* p = popen(command.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + command);
  std::string out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, p)) out += buffer;
  if (pclose(p) != 0) throw std::runtime_error(command + " failed");
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// The test's own cluster, in a folder beside the shared one named by `name`; removed at the end,
// also when an assertion failed.
struct own_cluster {
  explicit own_cluster(const std::string& name)
      : dir(env("GYRORTS_PG_DIR") + "-" + name + "-" + std::to_string(getpid())),
        url(pg("start", dir)) {}
  own_cluster(const own_cluster&) = delete;
  own_cluster& operator=(const own_cluster&) = delete;
  ~own_cluster() {
    try {
      pg("remove", dir);
    } catch (const std::exception& e) {
      std::printf("could not remove the test's PostgreSQL cluster: %s\n", e.what());
    }
  }
  std::string dir;
  std::string url;
};

}  // namespace gyrorts::e2e

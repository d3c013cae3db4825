// control_routes.hpp: the control endpoint's routes (GET /truth, faults, support advance, run-time
// parameters), independent of HTTP transport. Every endpoint is documented in docs/simulator.md.
#pragma once

#include "drivers/sim/simulator.hpp"

#include <string>
#include <string_view>

namespace gyrorts::sim {

struct control_answer {
  int status = 200;
  std::string body;  // JSON
};

// method "GET"/"POST", target with its query ("/truth?t=2026-01-01T00:00:00Z"), body (JSON or
// empty).
control_answer route_control(simulator& sim, std::string_view method, std::string_view target,
                             std::string_view body);

// Percent-decoding of a query value ('+' stays a plus: ISO 8601 offsets use it).
std::string percent_decode(std::string_view text);

}  // namespace gyrorts::sim

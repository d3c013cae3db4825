// scene_error.hpp: the simulator's names for the shared JSON field reader and its error.
#pragma once

#include "drivers/json/field_reader.hpp"

namespace gyrorts::sim {

// A scene or control-request error names the offending key as a JSON pointer
// ("/rts/angle_sigma_arcsec"); scenes are read with the same reader as the service's configuration.
using scene_error = drivers::field_error;
using field_reader = drivers::field_reader;

}  // namespace gyrorts::sim

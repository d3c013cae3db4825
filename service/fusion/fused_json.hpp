// fused_json.hpp: the stream, MQTT and REST form of a fused track's fix, and the text of a
// consistency alert.
#pragma once

#include "service/fusion/target_fusion.hpp"
#include "service/target_fix.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace gyrorts::service::fusion {

// The record of a fused fix (what is streamed and stored) with its geodetic position.
target_fix target_fix_of(const fused_fix& f, const geodetic_position& geodetic);

// {"type": "target", "target", "seq", "t", "northing", "easting", "height", "latitude",
//  "longitude", "ellipsoidal_height", "sigma": {...}, "velocity": {...}, "stations": [...],
//  "updated_by"} (docs/api.md, "Fused tracks").
nlohmann::json target_fix_to_json(const target_fix& f);

// What an operator reads when two stations disagree on a target (or agree again).
std::string alert_text(const std::string& target, const alert_change& change, double threshold);

}  // namespace gyrorts::service::fusion

// fused_json.hpp: the stream and MQTT form of a fused fix, and the text of a consistency alert.
#pragma once

#include "service/fix.hpp"
#include "service/fusion/target_fusion.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace gyrorts::service::fusion {

// {"type": "target", "target", "seq", "t", "northing", "easting", "height", "latitude",
//  "longitude", "ellipsoidal_height", "sigma": {...}, "velocity": {...}, "stations": [...],
//  "updated_by"} (docs/api.md, "Fused tracks").
nlohmann::json fused_to_json(const fused_fix& f, const geodetic_position& geodetic);

// What an operator reads when two stations disagree on a target (or agree again).
std::string alert_text(const std::string& target, const alert_change& change, double threshold);

}  // namespace gyrorts::service::fusion

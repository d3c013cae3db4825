// fix_json.hpp: the JSON forms of fixes, station events and set-ups (stream and REST share them).
#pragma once

#include "service/fix.hpp"
#include "service/setup_record.hpp"
#include "service/station_event.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace gyrorts::service {

// ISO 8601 UTC with microseconds: "2024-05-01T08:30:00.123456Z".
std::string format_utc(clock::time_point t);
// Accepts "YYYY-MM-DDTHH:MM:SS[.fffffffff](Z|+HH:MM|-HH:MM)", years 1900..2200; nullopt when
// malformed or out of range.
std::optional<clock::time_point> parse_utc(std::string_view text);

// A number, or null when it is not finite (an unknown geodetic value): null compares equal to
// null, where NaN would not.
nlohmann::json number_or_null(double value);

// Quality flag names of a bit set ("rc_warning", "kalman_rejected", "predicted", "stale_setup").
nlohmann::json quality_to_json(std::uint32_t quality);

// {"type":"fix","station","target","setup","seq","t","northing","easting","height","latitude",
//  "longitude","ellipsoidal_height","sigma":{"northing","easting","height","latitude","longitude",
//  "ellipsoidal_height"} (m),"velocity":{"northing","easting","height"},"quality":[]}; an unknown
// geodetic value is null.
nlohmann::json fix_to_json(const fix& value);
// {"type":"state","station","state","reason","t"}
nlohmann::json event_to_json(const station_event& event);
// The REST form of an event: the stream form plus "kind", "from" and "role".
nlohmann::json event_record_to_json(const station_event& event);
// {"id","station","t","northing","easting","height","omega_deg","convergence_arcsec",
//  "gyro_constant_arcsec","sigma":{"northing","easting","height","omega_arcsec"},"method",
//  "residuals","sigma0","quality"}
nlohmann::json setup_to_json(const setup_record& setup);

}  // namespace gyrorts::service

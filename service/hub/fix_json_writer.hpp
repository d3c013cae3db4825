// fix_json_writer.hpp: the stream JSON of a fix written straight into a buffer, byte for byte the
// text of fix_to_json(f).dump() (fix_json.hpp), without building a JSON tree.
#pragma once

#include "service/fix.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace gyrorts::service {

// Everything the fix frame is made of besides its two strings (station and target): enough to
// write the frame again byte for byte. The replay memory keeps these instead of the text.
struct fix_frame_values {
  std::int64_t seq = 0;
  std::int64_t setup_id = 0;
  clock::time_point measured_at;
  std::array<double, 3> position{};  // northing, easting, height (m)
  std::array<double, 3>
      geodetic{};  // latitude, longitude (deg), ellipsoidal height (m); NaN: unknown
  std::array<double, 3>
      sigma{};  // northing, easting, height (m): the covariance's diagonal's roots
  std::array<double, 3> velocity{};  // northing, easting, height (m/s)
  std::uint32_t quality = quality_ok;
};

fix_frame_values frame_values_of(const fix& value);

// The frame's text: the same bytes as fix_to_json(value).dump(), keys in the same (alphabetical)
// order, doubles as nlohmann::json prints them (its Grisu2 shortest round trip, ".0" after an
// integral value, exponent from 1e15 and below 1e-4), a value that is not finite as null, strings
// escaped as nlohmann::json escapes them (\", \\, \b, \f, \n, \r, \t, other control characters as
// \u00XX, everything else as it is). A station or target that is not valid UTF-8 throws the same
// nlohmann::json::type_error (316) as dump() does.
std::string fix_json(const fix& value);
std::string fix_json(const fix_frame_values& values, std::string_view station,
                     std::string_view target);

}  // namespace gyrorts::service

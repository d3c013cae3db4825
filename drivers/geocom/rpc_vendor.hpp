// rpc_vendor.hpp: the vendor extensions for the gyro (GYR_*) and the levelling device (LEV_*).
#pragma once

#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/typed_reply.hpp"

#include <chrono>
#include <cstdint>

namespace gyrorts::geocom {

// Not GeoCOM: numbers 31001..31004 lie outside every published subsystem range. See rpc.hpp and
// docs/geocom.md; gyrorts-sim implements them with these encoders.

enum class north_seek_state : std::int64_t { idle = 0, running = 1, done = 2, failed = 3 };
enum class levelling_state : std::int64_t { idle = 0, levelling = 1, level = 2, failed = 3 };

// GYR_StartNorthSeek 31001: %R1Q,31001: -> rc
request gyr_start_north_seek_request();

// GYR_GetNorthSeekResult 31002: %R1Q,31002: -> rc, state, hz, gyro_azimuth, sigma, elapsed_ms
// hz: the circle reading the telescope pointed at; gyro_azimuth: its gyro azimuth (rad).
struct gyr_get_north_seek_result_reply {
  int rc = 0;
  north_seek_state state = north_seek_state::idle;
  double hz = 0.0;
  double gyro_azimuth = 0.0;
  double sigma = 0.0;
  std::chrono::milliseconds elapsed{0};
  friend bool operator==(const gyr_get_north_seek_result_reply&,
                         const gyr_get_north_seek_result_reply&) = default;
};
request gyr_get_north_seek_result_request();
result<gyr_get_north_seek_result_reply> parse_gyr_get_north_seek_result(const reply& message);
reply to_reply(const gyr_get_north_seek_result_reply& value);

// LEV_GetStatus 31003: %R1Q,31003: -> rc, state, cross_incline, length_incline, compensator_range
struct lev_get_status_reply {
  int rc = 0;
  levelling_state state = levelling_state::idle;
  double cross_incline = 0.0;
  double length_incline = 0.0;
  double compensator_range = 0.0;
  friend bool operator==(const lev_get_status_reply&, const lev_get_status_reply&) = default;
};
request lev_get_status_request();
result<lev_get_status_reply> parse_lev_get_status(const reply& message);
reply to_reply(const lev_get_status_reply& value);

// LEV_StartLevelling 31004: %R1Q,31004: -> rc
request lev_start_levelling_request();

}  // namespace gyrorts::geocom

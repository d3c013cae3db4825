// profile.hpp: the instrument families gyrorts-sim can play, and which RPCs each one answers.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace gyrorts::sim {

// gyro_rts: a gyro-equipped robotic total station with a levelling device (every RPC the
// simulator knows, the project's vendor RPCs 31001-31004 included); ts: a current robotic total
// station (TS/MS/TM series) without those vendor RPCs; tps1200: a TPS1200 without the PowerSearch
// option, and without TMC_GetFullMeas as well.
enum class instrument_profile : std::uint8_t { gyro_rts, ts, tps1200 };

std::optional<instrument_profile> profile_from_name(std::string_view name);
const char* to_string(instrument_profile profile);

// Whether an instrument of `profile` has RPC `number`. Those it lacks answer
// GRC_COM_PROC_UNAVAIL (3081), as a real instrument does.
bool profile_has(instrument_profile profile, std::uint32_t number);

// The ATR lock's RPCs (AUS_SetUserLockState, AUS_GetUserLockState, AUT_LockIn), which an
// instrument without the lock option (scene key instrument.lock false) answers with 3081.
bool is_lock_rpc(std::uint32_t number);

// CSV_GetDeviceConfig's defaults per profile: the accuracy class (gyro-rts and ts: 600, a Viva TS
// 1"; tps1200: 203, a TPS1200 1") and the options (motorised, ATR, reflectorless EDM and, but for
// tps1200, PowerSearch).
std::int64_t profile_device_class(instrument_profile profile);
std::int64_t profile_device_options(instrument_profile profile);

// Whether TMC_DoMeasure takes the tracking program 2 (TMC_TRK_DIST), which the TPS1200 and later
// families no longer have: they answer GRC_IVPARAM (2).
bool profile_has_tracking_program(instrument_profile profile);

}  // namespace gyrorts::sim

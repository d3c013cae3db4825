// profile.cpp: which RPCs each simulated instrument family answers.
#include "drivers/sim/profile.hpp"

#include "drivers/geocom/rpc.hpp"

namespace gyrorts::sim {

namespace rpc = geocom::rpc;

std::optional<instrument_profile> profile_from_name(std::string_view name) {
  if (name == "gyro-rts") return instrument_profile::gyro_rts;
  if (name == "ts") return instrument_profile::ts;
  if (name == "tps1200") return instrument_profile::tps1200;
  return std::nullopt;
}

const char* to_string(instrument_profile profile) {
  switch (profile) {
    case instrument_profile::gyro_rts:
      return "gyro-rts";
    case instrument_profile::ts:
      return "ts";
    case instrument_profile::tps1200:
      return "tps1200";
  }
  return "?";
}

namespace {

bool is_vendor(std::uint32_t number) {
  return number == rpc::gyr_start_north_seek || number == rpc::gyr_get_north_seek_result ||
         number == rpc::lev_get_status || number == rpc::lev_start_levelling;
}

bool is_power_search(std::uint32_t number) {
  return number == rpc::aut_ps_set_range || number == rpc::aut_ps_enable_range ||
         number == rpc::aut_ps_search_next || number == rpc::aut_ps_search_window;
}

}  // namespace

bool profile_has(instrument_profile profile, std::uint32_t number) {
  switch (profile) {
    case instrument_profile::gyro_rts:
      return true;
    case instrument_profile::ts:
      return !is_vendor(number);
    case instrument_profile::tps1200:
      return !is_vendor(number) && !is_power_search(number) && number != rpc::tmc_get_full_meas;
  }
  return false;
}

bool is_lock_rpc(std::uint32_t number) {
  return number == rpc::aus_set_user_lock_state || number == rpc::aus_get_user_lock_state ||
         number == rpc::aut_lock_in;
}

std::int64_t profile_device_class(instrument_profile profile) {
  return profile == instrument_profile::tps1200 ? 203 : 600;
}

std::int64_t profile_device_options(instrument_profile profile) {
  constexpr std::int64_t motorised = 0x4, atr = 0x8, reflectorless = 0x400, power_search = 0x800;
  const std::int64_t base = motorised | atr | reflectorless;
  return profile == instrument_profile::tps1200 ? base : base | power_search;
}

bool profile_has_tracking_program(instrument_profile profile) {
  return profile == instrument_profile::gyro_rts;
}

}  // namespace gyrorts::sim

// device_config.hpp: what CSV_GetDeviceConfig's two numbers mean (accuracy class, fitted options).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gyrorts::geocom {

// TPS_DEVICE_TYPE bits (GeoCOM reference manuals, TPS1100 to Viva/TS): the options fitted.
enum device_option : std::uint32_t {
  device_motorised = 0x4,
  device_atr = 0x8,
  device_guide_light = 0x10,
  device_database = 0x20,
  device_diode_laser = 0x40,
  device_laser_plummet = 0x80,
  device_autocollimation = 0x100,
  device_laser_pointer = 0x200,
  device_reflectorless = 0x400,
  device_power_search = 0x800,
};

// "TPS1200 1\"", "Viva TS 2\"", ...; "class N" for a code the manuals do not list.
std::string device_class_name(std::int64_t device_class);

// The names of the set bits, in bit order: "motorised", "atr", "guide_light", "database",
// "diode_laser", "laser_plummet", "autocollimation", "laser_pointer", "reflectorless",
// "power_search"; a set bit the manuals do not name as "bit 0xN".
std::vector<std::string> device_option_names(std::uint32_t device_type);

// What gyrorts cannot work without, from the bits: "" when both are fitted, else what is missing
// ("no motorisation", "no ATR", "no motorisation and no ATR").
std::string missing_for_tracking(std::uint32_t device_type);

}  // namespace gyrorts::geocom

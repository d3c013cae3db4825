// device_config.cpp: names of the GeoCOM accuracy classes and option bits.
#include "drivers/geocom/device_config.hpp"

#include <array>
#include <cstdio>
#include <string_view>
#include <utility>

namespace gyrorts::geocom {

namespace {

// TPS_DEVICE_CLASS, from the TPS1100, TPS1200 and Viva/TS GeoCOM reference manuals.
constexpr std::array<std::pair<std::int64_t, std::string_view>, 34> classes{{
    {0, "TPS1000 3\""},     {1, "TPS1000 1.5\""},    {2, "TPS1000 1\""},
    {3, "TPS2000"},         {4, "TPS2000"},          {5, "TPS1000"},
    {6, "TPS2000"},         {7, "TPS5000"},          {8, "TPS5000"},
    {100, "TPS1100 2\""},   {101, "TPS1100 3\""},    {102, "TPS1100 5\""},
    {103, "TPS1100 1\""},   {200, "TPS1200 2\""},    {201, "TPS1200 3\""},
    {202, "TPS1200 5\""},   {203, "TPS1200 1\""},    {300, "TS30/TM30 0.5\""},
    {301, "TS30/TM30 1\""}, {350, "TDRA6000 0.5\""}, {500, "TS 1\""},
    {501, "TS 2\""},        {502, "TS 3\""},         {503, "TS 5\""},
    {504, "TS 6\""},        {505, "TS 7\""},         {506, "TS 10\""},
    {600, "Viva TS 1\""},   {601, "Viva TS 2\""},    {602, "Viva TS 3\""},
    {603, "Viva TS 4\""},   {604, "Viva TS 5\""},    {650, "TS50/TM50 0.5\""},
    {651, "TS50/TM50 1\""},
}};

constexpr std::array<std::pair<std::uint32_t, std::string_view>, 10> options{{
    {device_motorised, "motorised"},
    {device_atr, "atr"},
    {device_guide_light, "guide_light"},
    {device_database, "database"},
    {device_diode_laser, "diode_laser"},
    {device_laser_plummet, "laser_plummet"},
    {device_autocollimation, "autocollimation"},
    {device_laser_pointer, "laser_pointer"},
    {device_reflectorless, "reflectorless"},
    {device_power_search, "power_search"},
}};

}  // namespace

std::string device_class_name(std::int64_t device_class) {
  for (const auto& [code, name] : classes)
    if (code == device_class) return std::string(name);
  return "class " + std::to_string(device_class);
}

std::vector<std::string> device_option_names(std::uint32_t device_type) {
  std::vector<std::string> out;
  for (std::uint32_t bit = 1; bit != 0; bit <<= 1) {
    if (!(device_type & bit)) continue;
    bool named = false;
    for (const auto& [b, name] : options) {
      if (b == bit) {
        out.emplace_back(name);
        named = true;
      }
    }
    if (!named && bit > 0x3) {  // bits 0 and 1: the TPS1000's tachymeter kinds, not options
      char text[24];
      std::snprintf(text, sizeof text, "bit 0x%X", bit);
      out.emplace_back(text);
    }
  }
  return out;
}

std::string missing_for_tracking(std::uint32_t device_type) {
  const bool motor = device_type & device_motorised, atr = device_type & device_atr;
  if (motor && atr) return "";
  if (!motor && !atr) return "no motorisation and no ATR";
  return motor ? "no ATR" : "no motorisation";
}

}  // namespace gyrorts::geocom

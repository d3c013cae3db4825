// capabilities.cpp: the configuration's choice of optional functions against the instrument's.
#include "service/station/capabilities.hpp"

namespace gyrorts::service {

drivers::capabilities capabilities_in_use(const station_config& station,
                                          const drivers::capabilities& probed) {
  drivers::capabilities c = probed;
  if (station.gyro == "geocom-extension") c.gyro = true;
  if (station.gyro == "none") c.gyro = false;
  if (station.levelling == "geocom-extension") c.levelling_device = true;
  if (station.levelling == "compensator") c.levelling_device = false;
  return c;
}

namespace {
std::string source(const std::string& choice) {
  return choice == "auto" ? " (found)" : " (configured)";
}
}  // namespace

std::string describe_capabilities(const station_config& station,
                                  const drivers::capabilities& probed,
                                  const drivers::capabilities& in_use) {
  std::string text =
      std::string("gyro: ") + (in_use.gyro ? "yes" : "none") + source(station.gyro) +
      ", levelling: " + (in_use.levelling_device ? "levelling device" : "compensator") +
      source(station.levelling) + ", PowerSearch: " + (in_use.power_search ? "yes" : "no") +
      ", lock: " + (in_use.lock ? "yes" : "no (a sight before every measurement)");
  if (in_use.gyro && !probed.gyro)
    text += "; the gyro is configured but the instrument answers that it has none";
  if (in_use.levelling_device && !probed.levelling_device)
    text += "; the levelling device is configured but the instrument answers that it has none";
  return text;
}

}  // namespace gyrorts::service

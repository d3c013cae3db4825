// gyro_constants.hpp: the gyro constant in use per instrument (serial number): the latest accepted
// calibration, read from the store at start and replaced at each accept. Thread-safe.
#pragma once

#include "service/records/gyro_calibration.hpp"

#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace gyrorts::service {

class gyro_constants {
 public:
  // Takes `record` as its instrument's constant (an accept, or the store's latest at start).
  void accept(const records::gyro_calibration_record& record);
  std::optional<records::accepted_gyro_constant> find(const std::string& serial) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, records::accepted_gyro_constant> by_serial_;
};

}  // namespace gyrorts::service

// gyro_constants.cpp: the accepted gyro constant per instrument serial number.
#include "service/station/gyro_constants.hpp"

namespace gyrorts::service {

void gyro_constants::accept(const records::gyro_calibration_record& record) {
  records::accepted_gyro_constant c;
  c.calibration = record.id;
  c.constant = record.result.gyro_constant;
  std::lock_guard lock(mutex_);
  by_serial_[record.serial] = c;
}

std::optional<records::accepted_gyro_constant> gyro_constants::find(
    const std::string& serial) const {
  std::lock_guard lock(mutex_);
  const auto it = by_serial_.find(serial);
  if (it == by_serial_.end()) return std::nullopt;
  return it->second;
}

}  // namespace gyrorts::service

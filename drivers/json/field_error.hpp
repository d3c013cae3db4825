// field_error.hpp: the error of a JSON document (configuration, scene, request) that names the key.
#pragma once

#include <stdexcept>
#include <string>

namespace gyrorts::drivers {

// What is wrong and where: the key is a JSON pointer ("/stations/0/instrument/port", "/" for the
// document itself), the message "key: reason".
class field_error : public std::runtime_error {
 public:
  field_error(std::string key, const std::string& reason)
      : std::runtime_error((key.empty() ? std::string("/") : key) + ": " + reason),
        key_(key.empty() ? "/" : std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

}  // namespace gyrorts::drivers

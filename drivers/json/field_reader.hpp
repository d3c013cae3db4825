// field_reader.hpp: typed, validated reads of one JSON object; every error names its key.
#pragma once

#include "drivers/json/field_error.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <set>
#include <string>
#include <string_view>

namespace gyrorts::drivers {

// Reads the fields of one JSON object (the configuration's, a scene's, a request body's); every
// failure is a field_error naming the key. finish() refuses keys that no read asked for, so a
// misspelt key is an error rather than silently ignored.
class field_reader {
 public:
  // `key` is the object's JSON pointer ("" for the document).
  field_reader(const nlohmann::json& object, std::string key);

  const std::string& key() const { return key_; }
  std::string key_of(std::string_view name) const;
  bool has(std::string_view name) const;

  double number(std::string_view name, double fallback, double min = -1e300,
                double max = 1e300) const;
  double required_number(std::string_view name, double min = -1e300, double max = 1e300) const;
  long long integer(std::string_view name, long long fallback, long long min, long long max) const;
  std::string string(std::string_view name, std::string fallback) const;
  // Present, a string, and not empty.
  std::string required_string(std::string_view name) const;
  bool boolean(std::string_view name, bool fallback) const;
  // The raw member (marked as read); a field_error when absent.
  const nlohmann::json& member(std::string_view name) const;
  // A nested object (an empty one when absent, so that its defaults apply).
  field_reader object(std::string_view name) const;
  // A nested array (an empty one when absent).
  const nlohmann::json& array(std::string_view name) const;

  // A field_error for the first key of the object that no read asked for.
  void finish() const;

 private:
  void refuse_nul(std::string_view name, const std::string& text) const;

  const nlohmann::json& json_;
  std::string key_;
  mutable std::set<std::string, std::less<>> seen_;
};

}  // namespace gyrorts::drivers

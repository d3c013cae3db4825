// scene_error.hpp: the scene's validation error (names the key) and a typed, validating JSON
// reader.
#pragma once

#include <nlohmann/json.hpp>

#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gyrorts::sim {

// A scene or control-request error that names the offending key as a JSON pointer
// ("/rts/angle_sigma_arcsec").
class scene_error : public std::runtime_error {
 public:
  scene_error(std::string key, const std::string& reason)
      : std::runtime_error((key.empty() ? std::string("/") : key) + ": " + reason),
        key_(key.empty() ? "/" : std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// Reads fields of one JSON object; every failure is a scene_error naming the key. finish() rejects
// keys that were never read, so a misspelt key is an error rather than silently ignored.
class field_reader {
 public:
  field_reader(const nlohmann::json& object, std::string key);

  const std::string& key() const { return key_; }
  std::string key_of(std::string_view name) const;
  bool has(std::string_view name) const;

  double number(std::string_view name, double fallback, double min, double max) const;
  double required_number(std::string_view name, double min, double max) const;
  long long integer(std::string_view name, long long fallback, long long min, long long max) const;
  std::string string(std::string_view name, std::string fallback) const;
  std::string required_string(std::string_view name) const;
  bool boolean(std::string_view name, bool fallback) const;
  // The raw member (marked as read); throws when absent.
  const nlohmann::json& member(std::string_view name) const;
  // A nested object (an empty one when absent, so that its defaults apply).
  field_reader object(std::string_view name) const;
  // A nested array (an empty one when absent).
  const nlohmann::json& array(std::string_view name) const;

  // Throws for the first key of the object that no read asked for.
  void finish() const;

 private:
  const nlohmann::json& json_;
  std::string key_;
  mutable std::set<std::string, std::less<>> seen_;
};

}  // namespace gyrorts::sim

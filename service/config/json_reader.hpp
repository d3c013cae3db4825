// json_reader.hpp: typed, validated reads from a JSON object that name the key on every error.
#pragma once

#include "service/config/config.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace gyrorts::service {

class json_reader {
 public:
  json_reader(const nlohmann::json& object, std::string key) : json_(object), key_(std::move(key)) {
    if (!json_.is_object()) throw config_error(key_.empty() ? "/" : key_, "must be an object");
  }

  const std::string& key() const { return key_; }
  std::string key_of(std::string_view name) const { return key_ + "/" + std::string(name); }
  bool has(std::string_view name) const { return json_.contains(name); }
  const nlohmann::json& raw(std::string_view name) const { return json_.at(std::string(name)); }

  json_reader object(std::string_view name) const {
    seen_.insert(std::string(name));
    if (!has(name)) return json_reader(empty_object(), key_of(name));
    return json_reader(raw(name), key_of(name));
  }

  double number(std::string_view name, double fallback, double min = -1e300,
                double max = 1e300) const {
    if (!has(name)) return fallback;
    return required_number(name, min, max);
  }

  double required_number(std::string_view name, double min = -1e300, double max = 1e300) const {
    seen_.insert(std::string(name));
    if (!has(name)) throw config_error(key_of(name), "is required");
    const auto& v = raw(name);
    if (!v.is_number()) throw config_error(key_of(name), "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d) || d < min || d > max)
      throw config_error(key_of(name), "must be between " + format(min) + " and " + format(max));
    return d;
  }

  long long integer(std::string_view name, long long fallback, long long min, long long max) const {
    seen_.insert(std::string(name));
    if (!has(name)) return fallback;
    const auto& v = raw(name);
    if (!v.is_number_integer()) throw config_error(key_of(name), "must be an integer");
    const auto i = v.get<long long>();
    if (i < min || i > max)
      throw config_error(key_of(name),
                         "must be between " + std::to_string(min) + " and " + std::to_string(max));
    return i;
  }

  std::string string(std::string_view name, std::string fallback) const {
    seen_.insert(std::string(name));
    if (!has(name)) return fallback;
    const auto& v = raw(name);
    if (!v.is_string()) throw config_error(key_of(name), "must be a string");
    return v.get<std::string>();
  }

  std::string required_string(std::string_view name) const {
    seen_.insert(std::string(name));
    if (!has(name)) throw config_error(key_of(name), "is required");
    auto s = string(name, "");
    if (s.empty()) throw config_error(key_of(name), "must not be empty");
    return s;
  }

  bool boolean(std::string_view name, bool fallback) const {
    seen_.insert(std::string(name));
    if (!has(name)) return fallback;
    const auto& v = raw(name);
    if (!v.is_boolean()) throw config_error(key_of(name), "must be true or false");
    return v.get<bool>();
  }

  const nlohmann::json& array(std::string_view name) const {
    seen_.insert(std::string(name));
    if (!has(name)) return empty_array();
    const auto& v = raw(name);
    if (!v.is_array()) throw config_error(key_of(name), "must be an array");
    return v;
  }

  // Refuses keys that were never read: a misspelt key must not be silently ignored.
  void no_unknown_keys() const {
    for (auto it = json_.begin(); it != json_.end(); ++it) {
      if (!seen_.count(it.key())) throw config_error(key_of(it.key()), "unknown key");
    }
  }

 private:
  static const nlohmann::json& empty_object() {
    static const nlohmann::json value = nlohmann::json::object();
    return value;
  }
  static const nlohmann::json& empty_array() {
    static const nlohmann::json value = nlohmann::json::array();
    return value;
  }
  static std::string format(double d) {
    nlohmann::json j = d;
    return j.dump();
  }

  const nlohmann::json& json_;
  std::string key_;
  mutable std::set<std::string> seen_;
};

}  // namespace gyrorts::service

// field_reader.cpp: the validating JSON field reader of the configuration, the scenes and requests.
#include "drivers/json/field_reader.hpp"

#include <cmath>
#include <cstdio>

namespace gyrorts::drivers {
namespace {

const nlohmann::json& empty_object() {
  static const nlohmann::json value = nlohmann::json::object();
  return value;
}

const nlohmann::json& empty_array() {
  static const nlohmann::json value = nlohmann::json::array();
  return value;
}

std::string format_bound(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

}  // namespace

field_reader::field_reader(const nlohmann::json& object, std::string key)
    : json_(object), key_(std::move(key)) {
  if (!json_.is_object()) throw field_error(key_, "must be an object");
}

std::string field_reader::key_of(std::string_view name) const {
  return key_ + "/" + std::string(name);
}

bool field_reader::has(std::string_view name) const {
  return json_.contains(name);
}

const nlohmann::json& field_reader::member(std::string_view name) const {
  seen_.insert(std::string(name));
  const auto it = json_.find(name);
  if (it == json_.end()) throw field_error(key_of(name), "is required");
  return *it;
}

double field_reader::required_number(std::string_view name, double min, double max) const {
  const auto& value = member(name);
  if (!value.is_number()) throw field_error(key_of(name), "must be a number");
  const double d = value.get<double>();
  if (!std::isfinite(d) || d < min || d > max) {
    throw field_error(key_of(name),
                      "must be between " + format_bound(min) + " and " + format_bound(max));
  }
  return d;
}

double field_reader::number(std::string_view name, double fallback, double min, double max) const {
  seen_.insert(std::string(name));
  if (!has(name)) return fallback;
  return required_number(name, min, max);
}

long long field_reader::integer(std::string_view name, long long fallback, long long min,
                                long long max) const {
  seen_.insert(std::string(name));
  if (!has(name)) return fallback;
  const auto& value = member(name);
  if (!value.is_number_integer()) throw field_error(key_of(name), "must be an integer");
  const auto i = value.get<long long>();
  if (i < min || i > max) {
    throw field_error(key_of(name),
                      "must be between " + std::to_string(min) + " and " + std::to_string(max));
  }
  return i;
}

// A NUL character has no place in any name, path or text of a configuration, and PostgreSQL can
// store it neither in text nor in jsonb.
void field_reader::refuse_nul(std::string_view name, const std::string& text) const {
  if (text.find('\0') != std::string::npos)
    throw field_error(key_of(name), "must not contain a NUL character (\\u0000)");
}

std::string field_reader::string(std::string_view name, std::string fallback) const {
  seen_.insert(std::string(name));
  if (!has(name)) return fallback;
  const auto& value = member(name);
  if (!value.is_string()) throw field_error(key_of(name), "must be a string");
  auto text = value.get<std::string>();
  refuse_nul(name, text);
  return text;
}

std::string field_reader::required_string(std::string_view name) const {
  const auto& value = member(name);
  if (!value.is_string()) throw field_error(key_of(name), "must be a string");
  auto text = value.get<std::string>();
  if (text.empty()) throw field_error(key_of(name), "must not be empty");
  refuse_nul(name, text);
  return text;
}

bool field_reader::boolean(std::string_view name, bool fallback) const {
  seen_.insert(std::string(name));
  if (!has(name)) return fallback;
  const auto& value = member(name);
  if (!value.is_boolean()) throw field_error(key_of(name), "must be true or false");
  return value.get<bool>();
}

field_reader field_reader::object(std::string_view name) const {
  seen_.insert(std::string(name));
  if (!has(name)) return field_reader(empty_object(), key_of(name));
  return field_reader(member(name), key_of(name));
}

const nlohmann::json& field_reader::array(std::string_view name) const {
  seen_.insert(std::string(name));
  if (!has(name)) return empty_array();
  const auto& value = member(name);
  if (!value.is_array()) throw field_error(key_of(name), "must be an array");
  return value;
}

void field_reader::finish() const {
  for (const auto& [name, value] : json_.items()) {
    if (!seen_.contains(name)) throw field_error(key_of(name), "is not a known key");
  }
}

}  // namespace gyrorts::drivers

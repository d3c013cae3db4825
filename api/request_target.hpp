// request_target.hpp: splits an HTTP request target into decoded path segments and query values.
#pragma once

#include "service/errors.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gyrorts::api {

// Percent-decoding ('+' is a space in the query only); errc::malformed on a bad escape, a NUL or a
// result that is not well-formed UTF-8.
service::result<std::string> percent_decode(std::string_view text, bool plus_is_space);

class query_params {
 public:
  query_params() = default;
  explicit query_params(std::vector<std::pair<std::string, std::string>> values)
      : values_(std::move(values)) {}

  // The last value given for `key`.
  std::optional<std::string_view> get(std::string_view key) const;
  bool has(std::string_view key) const { return get(key).has_value(); }

  // Typed access: nullopt when absent; errc::malformed when it is not of the type ("wrong type"),
  // errc::invalid_value when it is outside [min, max] or not finite.
  service::result<std::optional<std::int64_t>> get_int(std::string_view key, std::int64_t min,
                                                       std::int64_t max) const;
  service::result<std::optional<double>> get_double(std::string_view key) const;
  service::result<std::optional<std::chrono::system_clock::time_point>> get_time(
      std::string_view key) const;

  const std::vector<std::pair<std::string, std::string>>& all() const { return values_; }

 private:
  std::vector<std::pair<std::string, std::string>> values_;
};

struct request_target {
  std::string path;                   // decoded, for logs and static files
  std::vector<std::string> segments;  // decoded path segments ("/a/b/" -> "a", "b", "")
  query_params query;
};

// errc::malformed when the target is not an origin-form path ("/...") or badly escaped.
service::result<request_target> parse_request_target(std::string_view target);

}  // namespace gyrorts::api

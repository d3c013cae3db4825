// error_mapping.hpp: the one mapping from error codes (any category) to HTTP status and body.
#pragma once

#include "service/errors.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace gyrorts::api {

struct http_error {
  unsigned status = 500;
  std::string code;     // machine-readable, e.g. "invalid_in_state"
  std::string message;  // for humans
};

// service::errc: 409 invalid_in_state, 404 unknown_*, 422 invalid_value, 400 malformed,
// 401 unauthorized, 403 forbidden, 413 too_large, 503 db_unavailable / busy.
// An instrument's error, by its drivers::instrument_condition: timeout 504 instrument_timeout;
// link_lost, busy 503 instrument_unavailable; every other condition 502 instrument_error.
// asio: 504 timed_out, 503 operation_aborted. Anything else: 500 internal.
http_error to_http(const service::failure& failure);

// {"error": {"code": ..., "message": ...}}
nlohmann::json error_body(std::string_view code, std::string_view message);

}  // namespace gyrorts::api

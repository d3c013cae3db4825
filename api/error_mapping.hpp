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
// geocom return codes: 502 instrument_error; geocom client codes: 504 instrument_timeout,
// 503 instrument_unavailable (link down, not connected, busy), 502 otherwise.
// asio: 504 timed_out, 503 operation_aborted. Anything else: 500 internal.
http_error to_http(const service::failure& failure);

// {"error": {"code": ..., "message": ...}}
nlohmann::json error_body(std::string_view code, std::string_view message);

}  // namespace gyrorts::api

// error_mapping.cpp: error codes of every category to HTTP status, code and message.
#include "api/error_mapping.hpp"

#include "drivers/instrument_error.hpp"

#include <boost/asio/error.hpp>
#include <boost/system/errc.hpp>

namespace gyrorts::api {
namespace {

unsigned service_status(service::errc code) {
  switch (code) {
    case service::errc::invalid_in_state:
      return 409;
    case service::errc::unknown_station:
    case service::errc::unknown_target:
    case service::errc::unknown_id:
      return 404;
    case service::errc::invalid_value:
      return 422;
    case service::errc::malformed:
      return 400;
    case service::errc::unauthorized:
      return 401;
    case service::errc::forbidden:
      return 403;
    case service::errc::too_large:
      return 413;
    case service::errc::db_unavailable:
    case service::errc::busy:
      return 503;
  }
  return 500;
}

// Any instrument's error, by its condition: the instrument did not answer (504), cannot be reached
// or is busy (503), or answered with an error (502). The message names the instrument's own code.
http_error instrument_error(const service::failure& f, std::string message) {
  using drivers::instrument_condition;
  if (f.code == instrument_condition::timeout)
    return {504, "instrument_timeout", std::move(message)};
  if (f.code == instrument_condition::link_lost || f.code == instrument_condition::busy)
    return {503, "instrument_unavailable", std::move(message)};
  return {502, "instrument_error", std::move(message)};
}

}  // namespace

http_error to_http(const service::failure& f) {
  const auto& cat = f.code.category();
  std::string message = f.message.empty() ? f.code.message() : f.message;
  if (cat == service::service_category()) {
    const auto code = static_cast<service::errc>(f.code.value());
    return {service_status(code), service::errc_name(code), std::move(message)};
  }
  if (drivers::is_instrument_error(f.code)) {
    // The code's own text ("GRC_AUT_NO_TARGET: ...") leads whatever the caller added.
    if (!f.message.empty()) message = f.code.message() + ": " + message;
    return instrument_error(f, std::move(message));
  }
  if (f.code == boost::asio::error::timed_out || f.code == boost::system::errc::timed_out) {
    return {504, "timeout", std::move(message)};
  }
  if (f.code == boost::asio::error::operation_aborted) {
    return {503, "busy", std::move(message)};
  }
  return {500, "internal", std::move(message)};
}

nlohmann::json error_body(std::string_view code, std::string_view message) {
  return {{"error", {{"code", code}, {"message", message}}}};
}

}  // namespace gyrorts::api

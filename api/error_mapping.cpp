// error_mapping.cpp: error codes of every category to HTTP status, code and message.
#include "api/error_mapping.hpp"

#include "drivers/geocom/errc.hpp"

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

http_error client_error(const service::failure& f) {
  using geocom::client_errc;
  switch (static_cast<client_errc>(f.code.value())) {
    case client_errc::timeout:
      return {504, "instrument_timeout", f.message};
    case client_errc::link_down:
    case client_errc::not_connected:
    case client_errc::connect_failed:
    case client_errc::busy:
      return {503, "instrument_unavailable", f.message};
    default:
      return {502, "instrument_error", f.message};
  }
}

}  // namespace

http_error to_http(const service::failure& f) {
  const auto& cat = f.code.category();
  std::string message = f.message.empty() ? f.code.message() : f.message;
  if (cat == service::service_category()) {
    const auto code = static_cast<service::errc>(f.code.value());
    return {service_status(code), service::errc_name(code), std::move(message)};
  }
  if (cat == geocom::rc_category()) {
    return {502, "instrument_error",
            std::string(geocom::rc_name(f.code.value())) + ": " + std::move(message)};
  }
  if (cat == geocom::client_category()) return client_error({f.code, std::move(message)});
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

// errors.hpp: the service's error category (service::errc), the failure value and result<T>.
#pragma once

#include <boost/assert/source_location.hpp>
#include <boost/system/error_category.hpp>
#include <boost/system/error_code.hpp>
#include <boost/system/result.hpp>
#include <boost/system/system_error.hpp>

#include <string>
#include <type_traits>
#include <utility>

namespace gyrorts::service {

// Expected failures of a request to the service. The api maps each to an HTTP status (in brackets)
// with api::to_http(); the mapping lives there, the codes live here.
enum class errc : int {
  invalid_in_state = 1,  // (409) the instruction is not valid in the station's current state
  unknown_station,       // (404)
  unknown_target,        // (404)
  unknown_id,            // (404) any other id (set-up, control point, ...)
  invalid_value,         // (422) well-formed but out of range / inconsistent
  malformed,             // (400) not parseable, wrong JSON type, missing required field
  unauthorized,          // (401) missing or unknown token
  forbidden,             // (403) the token's role may not do this
  too_large,             // (413) body, header or requested result too large
  db_unavailable,        // (503) the store cannot answer now
  busy,                  // (503) the station or service cannot take the request now
};

inline const char* errc_name(errc value) {
  switch (value) {
    case errc::invalid_in_state:
      return "invalid_in_state";
    case errc::unknown_station:
      return "unknown_station";
    case errc::unknown_target:
      return "unknown_target";
    case errc::unknown_id:
      return "unknown_id";
    case errc::invalid_value:
      return "invalid_value";
    case errc::malformed:
      return "malformed";
    case errc::unauthorized:
      return "unauthorized";
    case errc::forbidden:
      return "forbidden";
    case errc::too_large:
      return "too_large";
    case errc::db_unavailable:
      return "db_unavailable";
    case errc::busy:
      return "busy";
  }
  return "unknown";
}

class service_category_impl final : public boost::system::error_category {
 public:
  const char* name() const noexcept override { return "gyrorts.service"; }
  std::string message(int ev) const override {
    switch (static_cast<errc>(ev)) {
      case errc::invalid_in_state:
        return "not valid in the current state";
      case errc::unknown_station:
        return "unknown station";
      case errc::unknown_target:
        return "unknown target";
      case errc::unknown_id:
        return "unknown id";
      case errc::invalid_value:
        return "invalid value";
      case errc::malformed:
        return "malformed request";
      case errc::unauthorized:
        return "missing or invalid token";
      case errc::forbidden:
        return "the token's role does not allow this";
      case errc::too_large:
        return "too large";
      case errc::db_unavailable:
        return "database unavailable";
      case errc::busy:
        return "busy";
    }
    return "unknown service error";
  }
};

inline const boost::system::error_category& service_category() {
  static const service_category_impl instance;
  return instance;
}

inline boost::system::error_code make_error_code(errc value) {
  return {static_cast<int>(value), service_category()};
}

// A failure: a code (of any category: service, geocom, asio, ...) and a message for humans
// that says what exactly was wrong ("station s1 is in state tracking", "/0/northing: not a
// number").
struct failure {
  boost::system::error_code code;
  std::string message;

  failure() = default;
  // The one-argument constructors take exactly an error_code or an errc (templates, so that types
  // that merely convert to them, such as nlohmann::json, do not make result<json> ambiguous).
  template <class C,
            std::enable_if_t<std::is_same_v<std::decay_t<C>, boost::system::error_code>, int> = 0>
  failure(const C& c) : code(c), message(c.message()) {}  // NOLINT implicit
  template <class C, std::enable_if_t<std::is_same_v<std::decay_t<C>, errc>, int> = 0>
  failure(C c) : code(make_error_code(c)), message(code.message()) {}  // NOLINT implicit
  failure(boost::system::error_code c, std::string m) : code(c), message(std::move(m)) {}
  failure(errc c, std::string m) : code(make_error_code(c)), message(std::move(m)) {}
};

// Found by ADL when result<T>::value() is called on a failure.
[[noreturn]] inline void throw_exception_from_error(const failure& f,
                                                    const boost::source_location& loc) {
  boost::throw_exception(boost::system::system_error(f.code, f.message), loc);
}

// The result of a service operation: expected domain failures are values, infrastructure
// failures (bugs, out of memory) throw.
template <class T>
using result = boost::system::result<T, failure>;

}  // namespace gyrorts::service

template <>
struct boost::system::is_error_code_enum<gyrorts::service::errc> : std::true_type {};

// typed_reply.hpp: helpers that turn a parsed reply into typed values and typed values into a
// reply.
#pragma once

#include "drivers/geocom/codec.hpp"

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace gyrorts::geocom {

template <class T>
result<T> fail(boost::system::error_code ec) {
  return result<T>(boost::system::in_place_error, ec);
}

// The rule for every reply: a non-zero rc_com is that COM error; an rc of severity error is that
// error (its parameters are not trusted); otherwise (ok or a warning that still carries data) at
// least `count` parameters must follow, else client_errc::missing_params. Extra parameters, as
// newer firmware appends, are ignored.
inline result<void> check_reply(const reply& message, std::size_t count) {
  if (message.rc_com != 0) return make_rc_error(message.rc_com);
  if (rc_severity(message.rc) == severity::error) return make_rc_error(message.rc);
  if (message.params.size() < count) return make_error_code(client_errc::missing_params);
  return {};
}

// Instrument time stamps (ms) are longs on the wire; a decimal value is accepted and rounded.
inline result<std::chrono::milliseconds> decode_millis(std::string_view token) {
  if (auto as_long = decode_long(token)) return std::chrono::milliseconds(*as_long);
  auto as_double = decode_double(token);
  if (!as_double || std::fabs(*as_double) > 9.0e15) {
    return fail<std::chrono::milliseconds>(make_error_code(client_errc::bad_value));
  }
  return std::chrono::milliseconds(std::llround(*as_double));
}

// Decodes one token as T: double, std::int64_t, bool, std::string (quoted), bytes (hex) or
// std::chrono::milliseconds (a time stamp).
template <class T>
result<T> decode_as(std::string_view token) {
  if constexpr (std::is_same_v<T, std::chrono::milliseconds>) {
    return decode_millis(token);
  } else if constexpr (std::is_same_v<T, double>) {
    return decode_double(token);
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    return decode_long(token);
  } else if constexpr (std::is_same_v<T, bool>) {
    return decode_bool(token);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return decode_string(token);
  } else {
    static_assert(std::is_same_v<T, std::vector<std::uint8_t>>, "unsupported GeoCOM type");
    return decode_hex(token);
  }
}

namespace detail {
template <class... Ts, std::size_t... I>
result<std::tuple<Ts...>> read_params(const reply& message, std::index_sequence<I...>) {
  std::tuple<result<Ts>...> decoded{decode_as<Ts>(message.params[I])...};
  boost::system::error_code ec;
  ((ec = ec ? ec : (std::get<I>(decoded).has_value() ? ec : std::get<I>(decoded).error())), ...);
  if (ec) return fail<std::tuple<Ts...>>(ec);
  return std::tuple<Ts...>{std::move(*std::get<I>(decoded))...};
}

inline std::string encode_any(double v) {
  return encode_double(v);
}
inline std::string encode_any(std::int64_t v) {
  return encode_long(v);
}
inline std::string encode_any(bool v) {
  return encode_bool(v);
}
inline std::string encode_any(const std::string& v) {
  return encode_string(v);
}
inline std::string encode_any(const std::vector<std::uint8_t>& v) {
  return encode_hex(v);
}
inline std::string encode_any(std::chrono::milliseconds v) {
  return encode_long(v.count());
}
// Anything else (int, const char*, ...) must be converted explicitly: no silent bool or double.
template <class T>
std::string encode_any(const T&) = delete;
}  // namespace detail

// check_reply(message, sizeof...(Ts)), then decodes the first sizeof...(Ts) parameters.
template <class... Ts>
result<std::tuple<Ts...>> read_params(const reply& message) {
  if (auto ok = check_reply(message, sizeof...(Ts)); !ok) {
    return fail<std::tuple<Ts...>>(ok.error());
  }
  return detail::read_params<Ts...>(message, std::index_sequence_for<Ts...>{});
}

// A reply (rc_com 0, no trid) with rc and the values encoded by their C++ type.
template <class... Ts>
reply make_reply(int rc, const Ts&... values) {
  reply out;
  out.rc = rc;
  out.params.reserve(sizeof...(Ts));
  (out.params.push_back(detail::encode_any(values)), ...);
  return out;
}

// Builds a request from typed parameters (no trid: the client assigns it).
template <class... Ts>
request make_request(std::uint32_t rpc, const Ts&... values) {
  request out;
  out.rpc = rpc;
  out.params.reserve(sizeof...(Ts));
  (out.params.push_back(detail::encode_any(values)), ...);
  return out;
}

// The reply of an RPC that returns only its rc.
struct rc_reply {
  int rc = 0;
  friend bool operator==(const rc_reply&, const rc_reply&) = default;
};
inline result<rc_reply> parse_rc_only(const reply& message) {
  if (auto ok = check_reply(message, 0); !ok) return fail<rc_reply>(ok.error());
  return rc_reply{message.rc};
}

}  // namespace gyrorts::geocom

// instrument_error.hpp: what went wrong with an instrument, whatever its protocol (error
// conditions).
#pragma once

#include <boost/system/error_category.hpp>
#include <boost/system/error_condition.hpp>

#include <cstdint>
#include <type_traits>

namespace gyrorts::drivers {

// Error conditions every instrument driver maps its own codes onto (through its categories'
// default_error_condition), so that the service and the api compare `ec == instrument_condition::x`
// and never look at a protocol's numbers. A code that maps to none of them is not an instrument
// error (a programming error, say).
enum class instrument_condition : int {
  link_lost = 1,     // the link dropped, is not open, or could not be opened
  timeout,           // no answer within the request's time
  busy,              // the instrument (or its motors, EDM, ...) is busy with something else
  no_target,         // no prism found, or the lock on it was lost
  several_targets,   // more than one prism in the field of view
  not_available,     // the instrument has no such function, or it is not enabled
  out_of_range,      // a parameter or a measured quantity is outside the instrument's range
  instrument_fault,  // anything else the instrument or its protocol reported as an error
};
inline constexpr std::size_t instrument_condition_count = 8;

const boost::system::error_category& instrument_category() noexcept;
boost::system::error_condition make_error_condition(instrument_condition c) noexcept;
// "link_lost", "timeout", ...: stable names for logs and API bodies.
const char* to_string(instrument_condition c) noexcept;

// The station reaches the instrument no more: reconnect before anything else.
bool is_link_failure(const boost::system::error_code& ec) noexcept;
// The instrument answered, but the prism is not (or no longer) where it looked.
bool is_lost_prism(const boost::system::error_code& ec) noexcept;
// The code is one of an instrument's (it maps onto one of the conditions above).
bool is_instrument_error(const boost::system::error_code& ec) noexcept;

}  // namespace gyrorts::drivers

namespace boost::system {
template <>
struct is_error_condition_enum<gyrorts::drivers::instrument_condition> : std::true_type {};
}  // namespace boost::system

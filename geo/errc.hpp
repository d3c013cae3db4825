// errc.hpp: the geodetic library's error category: problems that have no solution (geo::errc).
#pragma once

#include <boost/system/error_category.hpp>
#include <boost/system/error_code.hpp>
#include <boost/system/result.hpp>

#include <type_traits>

namespace gyrorts::geo {

// Why a computation has no answer. These are facts about the data (the sights, the geometry),
// returned as values; a function called against its contract still throws.
enum class errc : int {
  no_sights = 1,             // a set-up needs at least one control sight
  needs_gyro_omega,          // one control point alone needs an orientation from the gyro
  control_point_at_station,  // a control point lies at the station: its direction is undefined
  points_too_close,          // the control points are too close together to orient the station
  singular_geometry,         // the sights do not determine the station (the normal matrix is
                             // singular)
};

const boost::system::error_category& geo_category() noexcept;
boost::system::error_code make_error_code(errc code) noexcept;

template <class T>
using result = boost::system::result<T, boost::system::error_code>;

}  // namespace gyrorts::geo

namespace boost::system {
template <>
struct is_error_code_enum<gyrorts::geo::errc> : std::true_type {};
}  // namespace boost::system

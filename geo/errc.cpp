// errc.cpp: names and messages of the geodetic library's error codes.
#include "geo/errc.hpp"

#include <string>

namespace gyrorts::geo {
namespace {

// Boost's error_category has a public non-virtual destructor; the category is a function-local
// static, never deleted through a base pointer.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class geo_category_impl final : public boost::system::error_category {
 public:
  const char* name() const noexcept override { return "geo"; }
  std::string message(int value) const override {
    switch (static_cast<errc>(value)) {
      case errc::no_sights:
        return "no control sights";
      case errc::needs_gyro_omega:
        return "one control point needs an orientation from the gyro";
      case errc::control_point_at_station:
        return "a control point lies at the station";
      case errc::points_too_close:
        return "the control points are too close together to orient the station";
      case errc::singular_geometry:
        return "the sights do not determine the station (singular geometry)";
    }
    return "geo error " + std::to_string(value);
  }
};
#pragma GCC diagnostic pop

}  // namespace

const boost::system::error_category& geo_category() noexcept {
  static const geo_category_impl instance;
  return instance;
}

boost::system::error_code make_error_code(errc code) noexcept {
  return {static_cast<int>(code), geo_category()};
}

}  // namespace gyrorts::geo

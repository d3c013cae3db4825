// engine_detail.hpp: helpers shared by the engine's handler files (parameter decoding, codes).
#pragma once

#include "drivers/geocom/codec.hpp"
#include "drivers/geocom/errc.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace gyrorts::sim::detail {

inline constexpr int rc_ok = 0;
inline constexpr int rc_ivparam = static_cast<int>(geocom::errc::ivparam);
inline constexpr int rc_instrument_tilt = static_cast<int>(geocom::errc::instrument_tilt);
inline constexpr int rc_no_full_correction = static_cast<int>(geocom::errc::tmc_no_full_correction);
inline constexpr int rc_angle_ok = static_cast<int>(geocom::errc::tmc_angle_ok);
inline constexpr int rc_angle_not_full_corr =
    static_cast<int>(geocom::errc::tmc_angle_not_full_corr);
inline constexpr int rc_tmc_busy = static_cast<int>(geocom::errc::tmc_busy);
inline constexpr int rc_mot_busy = static_cast<int>(geocom::errc::mot_busy);
inline constexpr int rc_no_target = static_cast<int>(geocom::errc::aut_no_target);
inline constexpr int rc_multiple_targets = static_cast<int>(geocom::errc::aut_multiple_targets);
inline constexpr int rc_not_enabled = static_cast<int>(geocom::errc::aut_not_enabled);
inline constexpr int rc_cant_decode = static_cast<int>(geocom::errc::com_cant_decode_req);
inline constexpr int rc_proc_unavail = static_cast<int>(geocom::errc::com_proc_unavail);

// AUT_Search, AUT_FineAdjust and AUT_SetSearchArea take the full width of their window; the
// simulator searches half of it either side of the centre.
inline double search_half(double full_width) {
  return 0.5 * full_width;
}

// The half-width in hz of a field `half` wide on the sky at zenith angle v (either face).
inline double hz_half_for(double half, double v) {
  return half / std::max(std::abs(std::sin(v)), 0.05);
}

// Typed access to a request's parameters; empty when absent or not of that type.
class args {
 public:
  explicit args(const geocom::request& r) : r_(r) {}
  std::size_t size() const { return r_.params.size(); }
  std::optional<double> real(std::size_t i) const {
    if (i >= r_.params.size()) return std::nullopt;
    auto v = geocom::decode_double(r_.params[i]);
    if (!v) return std::nullopt;
    return *v;
  }
  std::optional<std::int64_t> integer(std::size_t i) const {
    if (i >= r_.params.size()) return std::nullopt;
    auto v = geocom::decode_long(r_.params[i]);
    if (!v) return std::nullopt;
    return *v;
  }
  std::optional<bool> flag(std::size_t i) const {
    if (i >= r_.params.size()) return std::nullopt;
    auto v = geocom::decode_bool(r_.params[i]);
    if (!v) return std::nullopt;
    return *v;
  }

 private:
  const geocom::request& r_;
};

}  // namespace gyrorts::sim::detail

// rpc_vendor.cpp: requests and reply parsers of the GYR_* and LEV_* vendor extensions.
#include "drivers/geocom/rpc_vendor.hpp"

namespace gyrorts::geocom {
namespace {
std::int64_t code(auto value) {
  return static_cast<std::int64_t>(value);
}
using ms = std::chrono::milliseconds;
}  // namespace

request gyr_start_north_seek_request() {
  return make_request(rpc::gyr_start_north_seek);
}

request gyr_get_north_seek_result_request() {
  return make_request(rpc::gyr_get_north_seek_result);
}

result<gyr_get_north_seek_result_reply> parse_gyr_get_north_seek_result(const reply& message) {
  auto v = read_params<std::int64_t, double, double, double, ms>(message);
  if (!v) return fail<gyr_get_north_seek_result_reply>(v.error());
  const auto& [state, hz, azimuth, sigma, elapsed] = *v;
  if (state < 0 || state > 3) {
    return fail<gyr_get_north_seek_result_reply>(make_error_code(client_errc::bad_value));
  }
  return gyr_get_north_seek_result_reply{
      message.rc, static_cast<north_seek_state>(state), hz, azimuth, sigma, elapsed};
}

reply to_reply(const gyr_get_north_seek_result_reply& x) {
  return make_reply(x.rc, code(x.state), x.hz, x.gyro_azimuth, x.sigma, x.elapsed);
}

request lev_get_status_request() {
  return make_request(rpc::lev_get_status);
}

result<lev_get_status_reply> parse_lev_get_status(const reply& message) {
  auto v = read_params<std::int64_t, double, double, double>(message);
  if (!v) return fail<lev_get_status_reply>(v.error());
  const auto& [state, cross, length, range] = *v;
  if (state < 0 || state > 3) {
    return fail<lev_get_status_reply>(make_error_code(client_errc::bad_value));
  }
  return lev_get_status_reply{message.rc, static_cast<levelling_state>(state), cross, length,
                              range};
}

reply to_reply(const lev_get_status_reply& x) {
  return make_reply(x.rc, code(x.state), x.cross_incline, x.length_incline, x.compensator_range);
}

request lev_start_levelling_request() {
  return make_request(rpc::lev_start_levelling);
}

}  // namespace gyrorts::geocom

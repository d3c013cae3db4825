// rpc_aut.cpp: requests and reply parsers of the AUT_*, AUS_* and PowerSearch RPCs.
#include "drivers/geocom/rpc_aut.hpp"

namespace gyrorts::geocom {
namespace {
std::int64_t code(auto value) {
  return static_cast<std::int64_t>(value);
}
constexpr bool reserved = false;  // the trailing "bDummy" parameter, always 0
}  // namespace

request aut_make_positioning_request(double hz, double v, pos_mode pos, atr_mode atr) {
  return make_request(rpc::aut_make_positioning, hz, v, code(pos), code(atr), reserved);
}

request aut_change_face_request(pos_mode pos, atr_mode atr) {
  return make_request(rpc::aut_change_face, code(pos), code(atr), reserved);
}

request aut_fine_adjust_request(double search_hz, double search_v) {
  return make_request(rpc::aut_fine_adjust, search_hz, search_v, reserved);
}

request aut_search_request(double hz_area, double v_area) {
  return make_request(rpc::aut_search, hz_area, v_area, reserved);
}

request aut_lock_in_request() {
  return make_request(rpc::aut_lock_in);
}

request aus_set_user_atr_state_request(bool on) {
  return make_request(rpc::aus_set_user_atr_state, on);
}

request aus_set_user_lock_state_request(bool on) {
  return make_request(rpc::aus_set_user_lock_state, on);
}

request aus_get_user_lock_state_request() {
  return make_request(rpc::aus_get_user_lock_state);
}

result<aus_get_user_lock_state_reply> parse_aus_get_user_lock_state(const reply& message) {
  auto v = read_params<bool>(message);
  if (!v) return fail<aus_get_user_lock_state_reply>(v.error());
  return aus_get_user_lock_state_reply{message.rc, std::get<0>(*v)};
}

reply to_reply(const aus_get_user_lock_state_reply& value) {
  return make_reply(value.rc, value.on);
}

request aut_set_search_area_request(double center_hz, double center_v, double range_hz,
                                    double range_v, bool enabled) {
  return make_request(rpc::aut_set_search_area, center_hz, center_v, range_hz, range_v, enabled);
}

request aut_ps_enable_range_request(bool enable) {
  return make_request(rpc::aut_ps_enable_range, enable);
}

request aut_ps_set_range_request(std::int64_t min_m, std::int64_t max_m) {
  return make_request(rpc::aut_ps_set_range, min_m, max_m);
}

request aut_ps_search_window_request() {
  return make_request(rpc::aut_ps_search_window);
}

request aut_ps_search_next_request(search_direction direction, bool swing) {
  return make_request(rpc::aut_ps_search_next, code(direction), swing);
}

}  // namespace gyrorts::geocom

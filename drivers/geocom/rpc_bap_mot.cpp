// rpc_bap_mot.cpp: requests and reply parsers of the BAP_* and MOT_* RPCs.
#include "drivers/geocom/rpc_bap_mot.hpp"

namespace gyrorts::geocom {
namespace {
std::int64_t code(auto value) {
  return static_cast<std::int64_t>(value);
}
}  // namespace

request bap_set_target_type_request(target_type type) {
  return make_request(rpc::bap_set_target_type, code(type));
}

request bap_set_prism_type_request(prism_type type) {
  return make_request(rpc::bap_set_prism_type, code(type));
}

request bap_set_meas_prg_request(user_meas_prg program) {
  return make_request(rpc::bap_set_meas_prg, code(program));
}

request mot_start_controller_request(controller_mode mode) {
  return make_request(rpc::mot_start_controller, code(mode));
}

request mot_stop_controller_request(stop_mode mode) {
  return make_request(rpc::mot_stop_controller, code(mode));
}

request mot_read_lock_status_request() {
  return make_request(rpc::mot_read_lock_status);
}

result<mot_read_lock_status_reply> parse_mot_read_lock_status(const reply& message) {
  auto v = read_params<std::int64_t>(message);
  if (!v) return fail<mot_read_lock_status_reply>(v.error());
  const std::int64_t status = std::get<0>(*v);
  if (status < 0 || status > 2) {
    return fail<mot_read_lock_status_reply>(make_error_code(client_errc::bad_value));
  }
  return mot_read_lock_status_reply{message.rc, static_cast<lock_status>(status)};
}

reply to_reply(const mot_read_lock_status_reply& value) {
  return make_reply(value.rc, code(value.status));
}

}  // namespace gyrorts::geocom

// rpc_bap_mot.hpp: typed BAP_* (target, prism, measurement program) and MOT_* (controller) RPCs.
#pragma once

#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/typed_reply.hpp"

#include <cstdint>

namespace gyrorts::geocom {

// BAP_TARGET_TYPE
enum class target_type : std::int64_t { reflector = 0, reflectorless = 1 };
// BAP_PRISMTYPE
enum class prism_type : std::int64_t {
  round = 0,
  mini = 1,
  tape = 2,
  p360 = 3,
  user1 = 4,
  user2 = 5,
  user3 = 6,
  mini_360 = 7,
  mini_zero = 8,
  user = 9,
  hds_tape = 10,
  grz121_round = 11,
  mpr122 = 12,
};
// BAP_USER_MEASPRG
enum class user_meas_prg : std::int64_t {
  single_ref_standard = 0,
  single_ref_fast = 1,
  single_ref_visible = 2,
  single_rless_visible = 3,
  cont_ref_standard = 4,
  cont_ref_fast = 5,
  cont_rless_visible = 6,
  avg_ref_standard = 7,
  avg_ref_visible = 8,
  avg_rless_visible = 9,
  cont_ref_synchro = 10,
  single_ref_precise = 11,
};
// MOT_MODE (controller configuration)
enum class controller_mode : std::int64_t {
  posit = 0,
  oconst = 1,
  manupos = 2,
  lock = 3,
  brake = 4,
  term = 7,
};
// MOT_STOPMODE
enum class stop_mode : std::int64_t { normal = 0, shutdown = 1 };
// MOT_LOCK_STATUS
enum class lock_status : std::int64_t { locked_out = 0, locked_in = 1, prediction = 2 };

// BAP_SetTargetType 17021: %R1Q,17021:target_type -> rc
request bap_set_target_type_request(target_type type);

// BAP_SetPrismType 17008: %R1Q,17008:prism_type -> rc
request bap_set_prism_type_request(prism_type type);

// BAP_SetMeasPrg 17019: %R1Q,17019:user_meas_prg -> rc
request bap_set_meas_prg_request(user_meas_prg program);

// MOT_StartController 6001: %R1Q,6001:controller_mode -> rc
request mot_start_controller_request(controller_mode mode);

// MOT_StopController 6002: %R1Q,6002:stop_mode -> rc
request mot_stop_controller_request(stop_mode mode);

// MOT_ReadLockStatus 6021: %R1Q,6021: -> rc, lock_status
struct mot_read_lock_status_reply {
  int rc = 0;
  lock_status status = lock_status::locked_out;
  friend bool operator==(const mot_read_lock_status_reply&,
                         const mot_read_lock_status_reply&) = default;
};
request mot_read_lock_status_request();
result<mot_read_lock_status_reply> parse_mot_read_lock_status(const reply& message);
reply to_reply(const mot_read_lock_status_reply& value);

}  // namespace gyrorts::geocom

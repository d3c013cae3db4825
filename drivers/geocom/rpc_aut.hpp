// rpc_aut.hpp: typed AUT_*, AUS_* and PowerSearch RPCs (positioning, ATR, search, lock).
#pragma once

#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/typed_reply.hpp"

#include <cstdint>

namespace gyrorts::geocom {

// AUT_POSMODE
enum class pos_mode : std::int64_t { normal = 0, precise = 1 };
// AUT_ATRMODE
enum class atr_mode : std::int64_t { position = 0, target = 1 };
// AUT_DIRECTION
enum class search_direction : std::int64_t { clockwise = 1, anticlockwise = -1 };

// AUT_MakePositioning 9027: %R1Q,9027:hz,v,pos_mode,atr_mode,0 -> rc
request aut_make_positioning_request(double hz, double v, pos_mode pos, atr_mode atr);

// AUT_ChangeFace 9028: %R1Q,9028:pos_mode,atr_mode,0 -> rc
request aut_change_face_request(pos_mode pos, atr_mode atr);

// AUT_FineAdjust 9037: %R1Q,9037:search_hz,search_v,0 -> rc (search ranges, rad)
request aut_fine_adjust_request(double search_hz, double search_v);

// AUT_Search 9029: %R1Q,9029:hz_area,v_area,0 -> rc (search areas, rad)
request aut_search_request(double hz_area, double v_area);

// AUT_LockIn 9013: %R1Q,9013: -> rc
request aut_lock_in_request();

// AUS_SetUserAtrState 18005: %R1Q,18005:on_off -> rc
request aus_set_user_atr_state_request(bool on);

// AUS_SetUserLockState 18007: %R1Q,18007:on_off -> rc
// AUS_GetUserLockState 18008: %R1Q,18008: -> rc, on_off
struct aus_get_user_lock_state_reply {
  int rc = 0;
  bool on = false;
  friend bool operator==(const aus_get_user_lock_state_reply&,
                         const aus_get_user_lock_state_reply&) = default;
};
request aus_set_user_lock_state_request(bool on);
request aus_get_user_lock_state_request();
result<aus_get_user_lock_state_reply> parse_aus_get_user_lock_state(const reply& message);
reply to_reply(const aus_get_user_lock_state_reply& value);

// AUT_SetSearchArea 9043: %R1Q,9043:center_hz,center_v,range_hz,range_v,enabled -> rc
request aut_set_search_area_request(double center_hz, double center_v, double range_hz,
                                    double range_v, bool enabled);

// AUT_PS_EnableRange 9048: %R1Q,9048:enable -> rc
request aut_ps_enable_range_request(bool enable);

// AUT_PS_SetRange 9047: %R1Q,9047:min_dist,max_dist -> rc (whole metres, longs)
request aut_ps_set_range_request(std::int64_t min_m, std::int64_t max_m);

// AUT_PS_SearchWindow 9052: %R1Q,9052: -> rc
request aut_ps_search_window_request();

// AUT_PS_SearchNext 9051: %R1Q,9051:direction,swing -> rc
request aut_ps_search_next_request(search_direction direction, bool swing);

}  // namespace gyrorts::geocom

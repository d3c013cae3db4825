// rpc.hpp: GeoCOM RPC numbers the project uses (published ones and our vendor extensions) by name.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace gyrorts::geocom::rpc {

// Published GeoCOM RPCs (TPS1200/TS30/TS16 reference). Parameters and replies: docs/geocom.md.
inline constexpr std::uint32_t com_null_proc = 0;
inline constexpr std::uint32_t com_set_double_precision = 107;
inline constexpr std::uint32_t com_get_double_precision = 108;
inline constexpr std::uint32_t com_get_sw_version = 110;
inline constexpr std::uint32_t csv_get_instrument_no = 5003;
inline constexpr std::uint32_t csv_get_instrument_name = 5004;
inline constexpr std::uint32_t csv_get_int_temp = 5011;
inline constexpr std::uint32_t csv_get_sw_version = 5034;
inline constexpr std::uint32_t csv_get_device_config = 5035;
inline constexpr std::uint32_t csv_check_power = 5039;
inline constexpr std::uint32_t tmc_get_angle1 = 2003;
inline constexpr std::uint32_t tmc_set_incline_switch = 2006;
inline constexpr std::uint32_t tmc_do_measure = 2008;
inline constexpr std::uint32_t tmc_get_station = 2009;
inline constexpr std::uint32_t tmc_set_station = 2010;
inline constexpr std::uint32_t tmc_set_height = 2012;
inline constexpr std::uint32_t tmc_set_edm_mode = 2020;
inline constexpr std::uint32_t tmc_get_prism_corr = 2023;
inline constexpr std::uint32_t tmc_set_prism_corr = 2024;
inline constexpr std::uint32_t tmc_get_coordinate = 2082;
inline constexpr std::uint32_t tmc_get_angle5 = 2107;
inline constexpr std::uint32_t tmc_get_simple_mea = 2108;
inline constexpr std::uint32_t tmc_set_orientation = 2113;
inline constexpr std::uint32_t tmc_quick_dist = 2117;
inline constexpr std::uint32_t tmc_get_full_meas = 2167;
inline constexpr std::uint32_t mot_start_controller = 6001;
inline constexpr std::uint32_t mot_stop_controller = 6002;
inline constexpr std::uint32_t mot_read_lock_status = 6021;
inline constexpr std::uint32_t aut_lock_in = 9013;
inline constexpr std::uint32_t aut_make_positioning = 9027;
inline constexpr std::uint32_t aut_change_face = 9028;
inline constexpr std::uint32_t aut_search = 9029;
inline constexpr std::uint32_t aut_fine_adjust = 9037;
inline constexpr std::uint32_t aut_set_search_area = 9043;
inline constexpr std::uint32_t aut_ps_set_range = 9047;
inline constexpr std::uint32_t aut_ps_enable_range = 9048;
inline constexpr std::uint32_t aut_ps_search_next = 9051;
inline constexpr std::uint32_t aut_ps_search_window = 9052;
inline constexpr std::uint32_t bap_set_prism_type = 17008;
inline constexpr std::uint32_t bap_set_meas_prg = 17019;
inline constexpr std::uint32_t bap_set_target_type = 17021;
inline constexpr std::uint32_t aus_set_user_atr_state = 18005;
inline constexpr std::uint32_t aus_set_user_lock_state = 18007;
inline constexpr std::uint32_t aus_get_user_lock_state = 18008;

// Vendor extensions: the gyro and the levelling device are not part of GeoCOM. These numbers lie
// outside every published subsystem range, are implemented by gyrorts-sim and sit behind the
// instrument interface so that a real vendor's protocol can replace them.
//   31001 GYR_StartNorthSeek()      -> rc
//   31002 GYR_GetNorthSeekResult()  -> rc, state (long: 0 idle, 1 running, 2 done, 3 failed),
//                                      hz (double rad, circle reading the telescope pointed at),
//                                      gyro_azimuth (double rad), sigma (double rad),
//                                      elapsed_ms (long)
//   31003 LEV_GetStatus()           -> rc, state (long: 0 idle, 1 levelling, 2 level, 3 failed),
//                                      cross_incline, length_incline, compensator_range (double
//                                      rad)
//   31004 LEV_StartLevelling()      -> rc
inline constexpr std::uint32_t gyr_start_north_seek = 31001;
inline constexpr std::uint32_t gyr_get_north_seek_result = 31002;
inline constexpr std::uint32_t lev_get_status = 31003;
inline constexpr std::uint32_t lev_start_levelling = 31004;

// Signatures: comma-separated "name:type" with type d (double), l (long), b (bool 0/1),
// s (string) or h (hex bytes); `returns` lists the parameters after the rc.
struct rpc_info {
  std::uint32_t number;
  std::string_view name;     // GeoCOM spelling, e.g. "TMC_GetFullMeas"
  std::string_view params;   // e.g. "wait_ms:l,incline_prg:l"
  std::string_view returns;  // e.g. "hz:d,v:d,..."
};

struct field {
  std::string_view name;
  char type;  // 'd', 'l', 'b', 's' or 'h'
};
// Splits a signature into its fields (an empty signature has none).
std::vector<field> fields_of(std::string_view signature);
// The table entry of an RPC, or nullptr.
const rpc_info* find(std::uint32_t number);

// Every RPC above, sorted by number.
std::span<const rpc_info> all();
// "TMC_GetFullMeas" for 2167; empty for a number not in the table.
std::string_view name_of(std::uint32_t number);
// Case-insensitive lookup of a GeoCOM name, or a decimal number ("2167") of any RPC.
std::optional<std::uint32_t> parse(std::string_view name_or_number);

}  // namespace gyrorts::geocom::rpc

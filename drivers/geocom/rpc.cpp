// rpc.cpp: the table of RPC names and numbers, and lookups in it.
#include "drivers/geocom/rpc.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>

namespace gyrorts::geocom::rpc {
namespace {

constexpr std::array table{
    rpc_info{com_null_proc, "COM_NullProc"},
    rpc_info{com_set_double_precision, "COM_SetDoublePrecision"},
    rpc_info{com_get_double_precision, "COM_GetDoublePrecision"},
    rpc_info{com_get_sw_version, "COM_GetSWVersion"},
    rpc_info{tmc_get_angle1, "TMC_GetAngle1"},
    rpc_info{tmc_set_incline_switch, "TMC_SetInclineSwitch"},
    rpc_info{tmc_do_measure, "TMC_DoMeasure"},
    rpc_info{tmc_get_station, "TMC_GetStation"},
    rpc_info{tmc_set_station, "TMC_SetStation"},
    rpc_info{tmc_set_height, "TMC_SetHeight"},
    rpc_info{tmc_set_edm_mode, "TMC_SetEdmMode"},
    rpc_info{tmc_get_prism_corr, "TMC_GetPrismCorr"},
    rpc_info{tmc_set_prism_corr, "TMC_SetPrismCorr"},
    rpc_info{tmc_get_coordinate, "TMC_GetCoordinate"},
    rpc_info{tmc_get_angle5, "TMC_GetAngle5"},
    rpc_info{tmc_get_simple_mea, "TMC_GetSimpleMea"},
    rpc_info{tmc_set_orientation, "TMC_SetOrientation"},
    rpc_info{tmc_quick_dist, "TMC_QuickDist"},
    rpc_info{tmc_get_full_meas, "TMC_GetFullMeas"},
    rpc_info{csv_get_instrument_no, "CSV_GetInstrumentNo"},
    rpc_info{csv_get_instrument_name, "CSV_GetInstrumentName"},
    rpc_info{csv_get_int_temp, "CSV_GetIntTemp"},
    rpc_info{csv_check_power, "CSV_CheckPower"},
    rpc_info{mot_start_controller, "MOT_StartController"},
    rpc_info{mot_stop_controller, "MOT_StopController"},
    rpc_info{mot_read_lock_status, "MOT_ReadLockStatus"},
    rpc_info{aut_lock_in, "AUT_LockIn"},
    rpc_info{aut_make_positioning, "AUT_MakePositioning"},
    rpc_info{aut_change_face, "AUT_ChangeFace"},
    rpc_info{aut_search, "AUT_Search"},
    rpc_info{aut_fine_adjust, "AUT_FineAdjust"},
    rpc_info{aut_set_search_area, "AUT_SetSearchArea"},
    rpc_info{aut_ps_set_range, "AUT_PS_SetRange"},
    rpc_info{aut_ps_enable_range, "AUT_PS_EnableRange"},
    rpc_info{aut_ps_search_next, "AUT_PS_SearchNext"},
    rpc_info{aut_ps_search_window, "AUT_PS_SearchWindow"},
    rpc_info{bap_set_prism_type, "BAP_SetPrismType"},
    rpc_info{bap_set_meas_prg, "BAP_SetMeasPrg"},
    rpc_info{bap_set_target_type, "BAP_SetTargetType"},
    rpc_info{aus_set_user_atr_state, "AUS_SetUserAtrState"},
    rpc_info{aus_set_user_lock_state, "AUS_SetUserLockState"},
    rpc_info{aus_get_user_lock_state, "AUS_GetUserLockState"},
    rpc_info{gyr_start_north_seek, "GYR_StartNorthSeek"},
    rpc_info{gyr_get_north_seek_result, "GYR_GetNorthSeekResult"},
    rpc_info{lev_get_status, "LEV_GetStatus"},
    rpc_info{lev_start_levelling, "LEV_StartLevelling"},
};

static_assert(std::is_sorted(table.begin(), table.end(),
                             [](const rpc_info& a, const rpc_info& b) {
                               return a.number < b.number;
                             }),
              "the RPC table must be sorted by number");

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

std::span<const rpc_info> all() {
  return table;
}

std::string_view name_of(std::uint32_t number) {
  const auto* it = std::lower_bound(
      table.begin(), table.end(), number,
      [](const rpc_info& info, std::uint32_t value) { return info.number < value; });
  if (it == table.end() || it->number != number) return {};
  return it->name;
}

std::optional<std::uint32_t> parse(std::string_view name_or_number) {
  if (name_or_number.empty()) return std::nullopt;
  if (std::isdigit(static_cast<unsigned char>(name_or_number.front())) != 0) {
    std::uint32_t value = 0;
    const char* end = name_or_number.data() + name_or_number.size();
    auto [ptr, ec] = std::from_chars(name_or_number.data(), end, value);
    if (ec != std::errc{} || ptr != end) return std::nullopt;
    return value;
  }
  for (const rpc_info& info : table) {
    if (iequals(info.name, name_or_number)) return info.number;
  }
  return std::nullopt;
}

}  // namespace gyrorts::geocom::rpc

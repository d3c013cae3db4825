// rpc.cpp: the table of RPC names and numbers, and lookups in it.
#include "drivers/geocom/rpc.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>

namespace gyrorts::geocom::rpc {
namespace {

constexpr std::array table{
    rpc_info{com_null_proc, "COM_NullProc", "", ""},
    rpc_info{com_set_double_precision, "COM_SetDoublePrecision", "digits:l", ""},
    rpc_info{com_get_double_precision, "COM_GetDoublePrecision", "", "digits:l"},
    rpc_info{com_get_sw_version, "COM_GetSWVersion", "", "release:l,version:l,subversion:l"},
    rpc_info{tmc_get_angle1, "TMC_GetAngle1", "incline_prg:l",
             "hz:d,v:d,angle_accuracy:d,angle_time:l,cross_incline:d,length_incline:d,incline_"
             "accuracy:d,incline_time:l,face:l"},
    rpc_info{tmc_set_incline_switch, "TMC_SetInclineSwitch", "on:b", ""},
    rpc_info{tmc_do_measure, "TMC_DoMeasure", "measure_prg:l,incline_prg:l", ""},
    rpc_info{tmc_get_station, "TMC_GetStation", "", "e0:d,n0:d,h0:d,instrument_height:d"},
    rpc_info{tmc_set_station, "TMC_SetStation", "e0:d,n0:d,h0:d,instrument_height:d", ""},
    rpc_info{tmc_set_height, "TMC_SetHeight", "reflector_height:d", ""},
    rpc_info{tmc_set_edm_mode, "TMC_SetEdmMode", "edm_mode:l", ""},
    rpc_info{tmc_get_prism_corr, "TMC_GetPrismCorr", "", "prism_constant:d"},
    rpc_info{tmc_set_prism_corr, "TMC_SetPrismCorr", "prism_constant:d", ""},
    rpc_info{tmc_get_coordinate, "TMC_GetCoordinate", "wait_ms:l,incline_prg:l",
             "e:d,n:d,h:d,coord_time:l,e_cont:d,n_cont:d,h_cont:d,coord_cont_time:l"},
    rpc_info{tmc_get_angle5, "TMC_GetAngle5", "incline_prg:l", "hz:d,v:d"},
    rpc_info{tmc_get_simple_mea, "TMC_GetSimpleMea", "wait_ms:l,incline_prg:l",
             "hz:d,v:d,slope_distance:d"},
    rpc_info{tmc_set_orientation, "TMC_SetOrientation", "hz_orientation:d", ""},
    rpc_info{tmc_quick_dist, "TMC_QuickDist", "", "hz:d,v:d,slope_distance:d"},
    rpc_info{tmc_get_full_meas, "TMC_GetFullMeas", "wait_ms:l,incline_prg:l",
             "hz:d,v:d,angle_accuracy:d,cross_incline:d,length_incline:d,incline_accuracy:d,slope_"
             "distance:d,dist_time:l"},
    rpc_info{csv_get_instrument_no, "CSV_GetInstrumentNo", "", "serial:l"},
    rpc_info{csv_get_instrument_name, "CSV_GetInstrumentName", "", "name:s"},
    rpc_info{csv_get_int_temp, "CSV_GetIntTemp", "", "celsius:d"},
    rpc_info{csv_get_sw_version, "CSV_GetSWVersion", "", "release:l,version:l,subversion:l"},
    rpc_info{csv_get_device_config, "CSV_GetDeviceConfig", "", "device_class:l,device_type:l"},
    rpc_info{csv_check_power, "CSV_CheckPower", "",
             "capacity_percent:l,active_source:l,suggested_source:l"},
    rpc_info{mot_start_controller, "MOT_StartController", "controller_mode:l", ""},
    rpc_info{mot_stop_controller, "MOT_StopController", "stop_mode:l", ""},
    rpc_info{mot_read_lock_status, "MOT_ReadLockStatus", "", "lock_status:l"},
    rpc_info{aut_lock_in, "AUT_LockIn", "", ""},
    rpc_info{aut_make_positioning, "AUT_MakePositioning",
             "hz:d,v:d,pos_mode:l,atr_mode:l,reserved:b", ""},
    rpc_info{aut_change_face, "AUT_ChangeFace", "pos_mode:l,atr_mode:l,reserved:b", ""},
    rpc_info{aut_search, "AUT_Search", "hz_area:d,v_area:d,reserved:b", ""},
    rpc_info{aut_fine_adjust, "AUT_FineAdjust", "search_hz:d,search_v:d,reserved:b", ""},
    rpc_info{aut_set_search_area, "AUT_SetSearchArea",
             "center_hz:d,center_v:d,range_hz:d,range_v:d,enabled:b", ""},
    rpc_info{aut_ps_set_range, "AUT_PS_SetRange", "min_dist:l,max_dist:l", ""},
    rpc_info{aut_ps_enable_range, "AUT_PS_EnableRange", "enable:b", ""},
    rpc_info{aut_ps_search_next, "AUT_PS_SearchNext", "direction:l,swing:b", ""},
    rpc_info{aut_ps_search_window, "AUT_PS_SearchWindow", "", ""},
    rpc_info{bap_set_prism_type, "BAP_SetPrismType", "prism_type:l", ""},
    rpc_info{bap_set_meas_prg, "BAP_SetMeasPrg", "user_meas_prg:l", ""},
    rpc_info{bap_set_target_type, "BAP_SetTargetType", "target_type:l", ""},
    rpc_info{aus_set_user_atr_state, "AUS_SetUserAtrState", "on:b", ""},
    rpc_info{aus_set_user_lock_state, "AUS_SetUserLockState", "on:b", ""},
    rpc_info{aus_get_user_lock_state, "AUS_GetUserLockState", "", "on:b"},
    rpc_info{gyr_start_north_seek, "GYR_StartNorthSeek", "", ""},
    rpc_info{gyr_get_north_seek_result, "GYR_GetNorthSeekResult", "",
             "state:l,hz:d,gyro_azimuth:d,sigma:d,elapsed_ms:l"},
    rpc_info{lev_get_status, "LEV_GetStatus", "",
             "state:l,cross_incline:d,length_incline:d,compensator_range:d"},
    rpc_info{lev_start_levelling, "LEV_StartLevelling", "", ""},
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

const rpc_info* find(std::uint32_t number) {
  const auto* it = std::lower_bound(
      table.begin(), table.end(), number,
      [](const rpc_info& info, std::uint32_t value) { return info.number < value; });
  if (it == table.end() || it->number != number) return nullptr;
  return &*it;
}

std::string_view name_of(std::uint32_t number) {
  const rpc_info* info = find(number);
  return info == nullptr ? std::string_view{} : info->name;
}

std::vector<field> fields_of(std::string_view signature) {
  std::vector<field> out;
  while (!signature.empty()) {
    const std::size_t comma = signature.find(',');
    std::string_view item = signature.substr(0, comma);
    const std::size_t colon = item.rfind(':');
    if (colon != std::string_view::npos && colon + 2 == item.size()) {
      out.push_back(field{item.substr(0, colon), item.back()});
    }
    signature = comma == std::string_view::npos ? std::string_view{} : signature.substr(comma + 1);
  }
  return out;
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

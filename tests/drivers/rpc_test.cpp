// rpc_test.cpp: byte-exact request and reply tables for every typed RPC, and the reply rules.
#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/rpc_aut.hpp"
#include "drivers/geocom/rpc_bap_mot.hpp"
#include "drivers/geocom/rpc_com.hpp"
#include "drivers/geocom/rpc_tmc.hpp"
#include "drivers/geocom/rpc_vendor.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <set>

namespace gyrorts::geocom {
namespace {

using std::chrono::milliseconds;

struct request_case {
  const char* name;
  request built;
  const char* wire;
};

// Values are exactly representable binary fractions, so every expected text is exact.
TEST(RpcRequests, ByteExactForEveryRpc) {
  const request_case cases[] = {
      {"COM_NullProc", com_null_proc_request(), "%R1Q,0:\r\n"},
      {"COM_SetDoublePrecision", com_set_double_precision_request(15), "%R1Q,107:15\r\n"},
      {"COM_GetDoublePrecision", com_get_double_precision_request(), "%R1Q,108:\r\n"},
      {"COM_GetSWVersion", com_get_sw_version_request(), "%R1Q,110:\r\n"},
      {"CSV_GetInstrumentNo", csv_get_instrument_no_request(), "%R1Q,5003:\r\n"},
      {"CSV_GetInstrumentName", csv_get_instrument_name_request(), "%R1Q,5004:\r\n"},
      {"CSV_GetIntTemp", csv_get_int_temp_request(), "%R1Q,5011:\r\n"},
      {"CSV_GetSWVersion", csv_get_sw_version_request(), "%R1Q,5034:\r\n"},
      {"CSV_GetDeviceConfig", csv_get_device_config_request(), "%R1Q,5035:\r\n"},
      {"CSV_CheckPower", csv_check_power_request(), "%R1Q,5039:\r\n"},
      {"TMC_GetAngle1", tmc_get_angle1_request(incline_prg::automatic), "%R1Q,2003:1\r\n"},
      {"TMC_GetAngle5", tmc_get_angle5_request(incline_prg::measure), "%R1Q,2107:0\r\n"},
      {"TMC_GetSimpleMea", tmc_get_simple_mea_request(milliseconds(500), incline_prg::automatic),
       "%R1Q,2108:500,1\r\n"},
      {"TMC_DoMeasure", tmc_do_measure_request(measure_prg::def_dist, incline_prg::automatic),
       "%R1Q,2008:1,1\r\n"},
      {"TMC_DoMeasure(trk)", tmc_do_measure_request(measure_prg::trk_dist, incline_prg::plane),
       "%R1Q,2008:2,2\r\n"},
      {"TMC_GetCoordinate", tmc_get_coordinate_request(milliseconds(1000), incline_prg::automatic),
       "%R1Q,2082:1000,1\r\n"},
      {"TMC_GetFullMeas", tmc_get_full_meas_request(milliseconds(2000), incline_prg::automatic),
       "%R1Q,2167:2000,1\r\n"},
      {"TMC_QuickDist", tmc_quick_dist_request(), "%R1Q,2117:\r\n"},
      {"TMC_SetOrientation", tmc_set_orientation_request(1.5), "%R1Q,2113:1.5\r\n"},
      {"TMC_SetStation", tmc_set_station_request(1000.25, 2000.5, -350.125, 1.5),
       "%R1Q,2010:1000.25,2000.5,-350.125,1.5\r\n"},
      {"TMC_GetStation", tmc_get_station_request(), "%R1Q,2009:\r\n"},
      {"TMC_SetHeight", tmc_set_height_request(0.125), "%R1Q,2012:0.125\r\n"},
      {"TMC_SetEdmMode", tmc_set_edm_mode_request(edm_mode_code::cont_dynamic), "%R1Q,2020:7\r\n"},
      {"TMC_SetInclineSwitch", tmc_set_incline_switch_request(true), "%R1Q,2006:1\r\n"},
      {"TMC_SetPrismCorr", tmc_set_prism_corr_request(-0.0175), "%R1Q,2024:-0.0175\r\n"},
      {"TMC_GetPrismCorr", tmc_get_prism_corr_request(), "%R1Q,2023:\r\n"},
      {"BAP_SetTargetType", bap_set_target_type_request(target_type::reflector),
       "%R1Q,17021:0\r\n"},
      {"BAP_SetPrismType", bap_set_prism_type_request(prism_type::mini), "%R1Q,17008:1\r\n"},
      {"BAP_SetMeasPrg", bap_set_meas_prg_request(user_meas_prg::cont_ref_standard),
       "%R1Q,17019:4\r\n"},
      {"AUT_MakePositioning",
       aut_make_positioning_request(0.75, 1.625, pos_mode::precise, atr_mode::position),
       "%R1Q,9027:0.75,1.625,1,0,0\r\n"},
      {"AUT_ChangeFace", aut_change_face_request(pos_mode::normal, atr_mode::target),
       "%R1Q,9028:0,1,0\r\n"},
      {"AUT_FineAdjust", aut_fine_adjust_request(0.0625, 0.03125),
       "%R1Q,9037:0.0625,0.03125,0\r\n"},
      {"AUT_Search", aut_search_request(0.25, 0.125), "%R1Q,9029:0.25,0.125,0\r\n"},
      {"AUT_LockIn", aut_lock_in_request(), "%R1Q,9013:\r\n"},
      {"AUS_SetUserAtrState", aus_set_user_atr_state_request(true), "%R1Q,18005:1\r\n"},
      {"AUS_SetUserLockState", aus_set_user_lock_state_request(false), "%R1Q,18007:0\r\n"},
      {"AUS_GetUserLockState", aus_get_user_lock_state_request(), "%R1Q,18008:\r\n"},
      {"AUT_SetSearchArea", aut_set_search_area_request(3.5, 1.5, 0.5, 0.25, true),
       "%R1Q,9043:3.5,1.5,0.5,0.25,1\r\n"},
      {"AUT_PS_EnableRange", aut_ps_enable_range_request(true), "%R1Q,9048:1\r\n"},
      {"AUT_PS_SetRange", aut_ps_set_range_request(5, 120), "%R1Q,9047:5,120\r\n"},
      {"AUT_PS_SearchWindow", aut_ps_search_window_request(), "%R1Q,9052:\r\n"},
      {"AUT_PS_SearchNext", aut_ps_search_next_request(search_direction::anticlockwise, false),
       "%R1Q,9051:-1,0\r\n"},
      {"MOT_StartController", mot_start_controller_request(controller_mode::lock),
       "%R1Q,6001:3\r\n"},
      {"MOT_StopController", mot_stop_controller_request(stop_mode::normal), "%R1Q,6002:0\r\n"},
      {"MOT_ReadLockStatus", mot_read_lock_status_request(), "%R1Q,6021:\r\n"},
      {"GYR_StartNorthSeek", gyr_start_north_seek_request(), "%R1Q,31001:\r\n"},
      {"GYR_GetNorthSeekResult", gyr_get_north_seek_result_request(), "%R1Q,31002:\r\n"},
      {"LEV_GetStatus", lev_get_status_request(), "%R1Q,31003:\r\n"},
      {"LEV_StartLevelling", lev_start_levelling_request(), "%R1Q,31004:\r\n"},
  };
  std::set<std::uint32_t> covered;
  for (const auto& c : cases) {
    EXPECT_EQ(encode_request(c.built), c.wire) << c.name;
    auto parsed = parse_request(c.wire);
    ASSERT_TRUE(parsed) << c.name;
    EXPECT_EQ(*parsed, c.built) << c.name;
    covered.insert(c.built.rpc);
    const rpc::rpc_info* info = rpc::find(c.built.rpc);
    ASSERT_NE(info, nullptr) << c.name;
    EXPECT_EQ(rpc::fields_of(info->params).size(), c.built.params.size()) << c.name;
  }
  for (const auto& info : rpc::all()) EXPECT_TRUE(covered.count(info.number)) << info.name;
}

TEST(RpcReplies, ByteExactParseAndEncode) {
  {
    const char* wire = "%R1P,0,0:0,15\r\n";
    EXPECT_EQ(*parse_com_get_double_precision(*parse_reply(wire)),
              (com_get_double_precision_reply{0, 15}));
    EXPECT_EQ(encode_reply(to_reply(com_get_double_precision_reply{0, 15})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,1,9,7\r\n";
    EXPECT_EQ(*parse_com_get_sw_version(*parse_reply(wire)),
              (com_get_sw_version_reply{0, 1, 9, 7}));
    EXPECT_EQ(encode_reply(to_reply(com_get_sw_version_reply{0, 1, 9, 7})), wire);
  }
  {
    // A TS16's firmware 1.51 build 1 (its GeoCOM release is another number), and a TPS1200 of
    // class 1201 (1") with motor, ATR and PowerSearch: 0x4 | 0x8 | 0x800 = 2060.
    const char* wire = "%R1P,0,0:0,1,51,1\r\n";
    EXPECT_EQ(*parse_csv_get_sw_version(*parse_reply(wire)),
              (csv_get_sw_version_reply{0, 1, 51, 1}));
    EXPECT_EQ(encode_reply(to_reply(csv_get_sw_version_reply{0, 1, 51, 1})), wire);
    const char* config = "%R1P,0,0:0,203,2060\r\n";
    EXPECT_EQ(*parse_csv_get_device_config(*parse_reply(config)),
              (csv_get_device_config_reply{0, 203, 2060}));
    EXPECT_EQ(encode_reply(to_reply(csv_get_device_config_reply{0, 203, 2060})), config);
  }
  {
    const char* wire = "%R1P,0,0:0,1234567\r\n";
    EXPECT_EQ(*parse_csv_get_instrument_no(*parse_reply(wire)),
              (csv_get_instrument_no_reply{0, 1234567}));
    EXPECT_EQ(encode_reply(to_reply(csv_get_instrument_no_reply{0, 1234567})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,\"TS60 \\\"gyro\\\"\"\r\n";
    EXPECT_EQ(*parse_csv_get_instrument_name(*parse_reply(wire)),
              (csv_get_instrument_name_reply{0, "TS60 \"gyro\""}));
    EXPECT_EQ(encode_reply(to_reply(csv_get_instrument_name_reply{0, "TS60 \"gyro\""})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,23.5\r\n";
    EXPECT_EQ(*parse_csv_get_int_temp(*parse_reply(wire)), (csv_get_int_temp_reply{0, 23.5}));
    EXPECT_EQ(encode_reply(to_reply(csv_get_int_temp_reply{0, 23.5})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,87,1,0\r\n";
    EXPECT_EQ(*parse_csv_check_power(*parse_reply(wire)), (csv_check_power_reply{0, 87, 1, 0}));
    EXPECT_EQ(encode_reply(to_reply(csv_check_power_reply{0, 87, 1, 0})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,0.5,1.5,0.0000048,123456,0.0001,-0.0002,0.00001,123460,1\r\n";
    const tmc_get_angle1_reply expected{0,
                                        0.5,
                                        1.5,
                                        0.0000048,
                                        milliseconds(123456),
                                        0.0001,
                                        -0.0002,
                                        0.00001,
                                        milliseconds(123460),
                                        1};
    EXPECT_EQ(*parse_tmc_get_angle1(*parse_reply(wire)), expected);
    EXPECT_EQ(encode_reply(to_reply(expected)), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,3.25,1.75\r\n";
    EXPECT_EQ(*parse_tmc_get_angle5(*parse_reply(wire)), (tmc_get_angle5_reply{0, 3.25, 1.75}));
    EXPECT_EQ(encode_reply(to_reply(tmc_get_angle5_reply{0, 3.25, 1.75})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,3.25,1.75,76.588\r\n";
    EXPECT_EQ(*parse_tmc_get_simple_mea(*parse_reply(wire)),
              (tmc_get_simple_mea_reply{0, 3.25, 1.75, 76.588}));
    EXPECT_EQ(encode_reply(to_reply(tmc_get_simple_mea_reply{0, 3.25, 1.75, 76.588})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,500.5,600.25,-20.125,9000,500.5,600.25,-20.125,9001\r\n";
    const tmc_get_coordinate_reply expected{
        0, 500.5, 600.25, -20.125, milliseconds(9000), 500.5, 600.25, -20.125, milliseconds(9001)};
    EXPECT_EQ(*parse_tmc_get_coordinate(*parse_reply(wire)), expected);
    EXPECT_EQ(encode_reply(to_reply(expected)), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,0.5,1.5,0.0000048,0.0001,-0.0002,0.00001,76.588,123456\r\n";
    const tmc_get_full_meas_reply expected{0,       0.5,     1.5,    0.0000048,           0.0001,
                                           -0.0002, 0.00001, 76.588, milliseconds(123456)};
    EXPECT_EQ(*parse_tmc_get_full_meas(*parse_reply(wire)), expected);
    EXPECT_EQ(encode_reply(to_reply(expected)), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,3.25,1.75,12.5\r\n";
    EXPECT_EQ(*parse_tmc_quick_dist(*parse_reply(wire)),
              (tmc_quick_dist_reply{0, 3.25, 1.75, 12.5}));
    EXPECT_EQ(encode_reply(to_reply(tmc_quick_dist_reply{0, 3.25, 1.75, 12.5})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,1000.25,2000.5,-350.125,1.5\r\n";
    EXPECT_EQ(*parse_tmc_get_station(*parse_reply(wire)),
              (tmc_station{0, 1000.25, 2000.5, -350.125, 1.5}));
    EXPECT_EQ(encode_reply(to_reply(tmc_station{0, 1000.25, 2000.5, -350.125, 1.5})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,-0.0175\r\n";
    EXPECT_EQ(*parse_tmc_get_prism_corr(*parse_reply(wire)),
              (tmc_get_prism_corr_reply{0, -0.0175}));
    EXPECT_EQ(encode_reply(to_reply(tmc_get_prism_corr_reply{0, -0.0175})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,1\r\n";
    EXPECT_EQ(*parse_aus_get_user_lock_state(*parse_reply(wire)),
              (aus_get_user_lock_state_reply{0, true}));
    EXPECT_EQ(encode_reply(to_reply(aus_get_user_lock_state_reply{0, true})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,2\r\n";
    EXPECT_EQ(*parse_mot_read_lock_status(*parse_reply(wire)),
              (mot_read_lock_status_reply{0, lock_status::prediction}));
    EXPECT_EQ(encode_reply(to_reply(mot_read_lock_status_reply{0, lock_status::prediction})), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,2,0.75,1.25,0.000436,481000\r\n";
    const gyr_get_north_seek_result_reply expected{0,        north_seek_state::done, 0.75, 1.25,
                                                   0.000436, milliseconds(481000)};
    EXPECT_EQ(*parse_gyr_get_north_seek_result(*parse_reply(wire)), expected);
    EXPECT_EQ(encode_reply(to_reply(expected)), wire);
  }
  {
    const char* wire = "%R1P,0,0:0,2,0.0001,-0.00005,0.0007\r\n";
    const lev_get_status_reply expected{0, levelling_state::level, 0.0001, -0.00005, 0.0007};
    EXPECT_EQ(*parse_lev_get_status(*parse_reply(wire)), expected);
    EXPECT_EQ(encode_reply(to_reply(expected)), wire);
  }
}

TEST(RpcReplies, WarningRcStillCarriesData) {
  // 1284 (accuracy not guaranteed) and 1283 (not fully corrected) come with a valid measurement.
  for (int rc : {1283, 1284, 1285}) {
    reply r = *parse_reply("%R1P,0,0:" + std::to_string(rc) + ",0.5,1.5,0,0,0,0,76.5,10");
    auto m = parse_tmc_get_full_meas(r);
    ASSERT_TRUE(m) << rc;
    EXPECT_EQ(m->rc, rc);
    EXPECT_EQ(m->hz, 0.5);
    EXPECT_EQ(rc_severity(m->rc), severity::warning);
  }
}

TEST(RpcReplies, ErrorRcIsTheError) {
  auto r = parse_tmc_get_full_meas(*parse_reply("%R1P,0,0:1292"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), errc::tmc_dist_error);
  auto com = parse_rc_only(*parse_reply("%R1P,3077,0:0"));
  ASSERT_FALSE(com);
  EXPECT_EQ(com.error(), errc::com_timedout);
  auto search = parse_rc_only(*parse_reply("%R1P,0,0:8710"));
  EXPECT_EQ(search.error(), errc::aut_no_target);
}

TEST(RpcReplies, BadValueIsAnError) {
  EXPECT_EQ(parse_tmc_get_angle5(*parse_reply("%R1P,0,0:0,\"x\",1")).error(),
            client_errc::bad_value);
  EXPECT_EQ(parse_mot_read_lock_status(*parse_reply("%R1P,0,0:0,7")).error(),
            client_errc::bad_value);
  EXPECT_EQ(parse_lev_get_status(*parse_reply("%R1P,0,0:0,4,0,0,0")).error(),
            client_errc::bad_value);
}

// A parser for every RPC that returns data, keyed by number.
using parser = std::function<bool(const reply&, boost::system::error_code&)>;

template <class F>
parser wrap(F f) {
  return [f](const reply& r, boost::system::error_code& ec) {
    auto out = f(r);
    if (!out) ec = out.error();
    return out.has_value();
  };
}

std::string sample_token(char type) {
  switch (type) {
    case 'd':
      return "0.5";
    case 'l':
      return "1";
    case 'b':
      return "1";
    case 's':
      return "\"x\"";
    default:
      return "'00'";
  }
}

TEST(RpcReplies, RcZeroWithMissingParamsIsAnErrorForEveryRpc) {
  const std::map<std::uint32_t, parser> parsers{
      {rpc::com_get_double_precision, wrap(parse_com_get_double_precision)},
      {rpc::com_get_sw_version, wrap(parse_com_get_sw_version)},
      {rpc::csv_get_instrument_no, wrap(parse_csv_get_instrument_no)},
      {rpc::csv_get_instrument_name, wrap(parse_csv_get_instrument_name)},
      {rpc::csv_get_int_temp, wrap(parse_csv_get_int_temp)},
      {rpc::csv_get_sw_version, wrap(parse_csv_get_sw_version)},
      {rpc::csv_get_device_config, wrap(parse_csv_get_device_config)},
      {rpc::csv_check_power, wrap(parse_csv_check_power)},
      {rpc::tmc_get_angle1, wrap(parse_tmc_get_angle1)},
      {rpc::tmc_get_angle5, wrap(parse_tmc_get_angle5)},
      {rpc::tmc_get_simple_mea, wrap(parse_tmc_get_simple_mea)},
      {rpc::tmc_get_coordinate, wrap(parse_tmc_get_coordinate)},
      {rpc::tmc_get_full_meas, wrap(parse_tmc_get_full_meas)},
      {rpc::tmc_quick_dist, wrap(parse_tmc_quick_dist)},
      {rpc::tmc_get_station, wrap(parse_tmc_get_station)},
      {rpc::tmc_get_prism_corr, wrap(parse_tmc_get_prism_corr)},
      {rpc::aus_get_user_lock_state, wrap(parse_aus_get_user_lock_state)},
      {rpc::mot_read_lock_status, wrap(parse_mot_read_lock_status)},
      {rpc::gyr_get_north_seek_result, wrap(parse_gyr_get_north_seek_result)},
      {rpc::lev_get_status, wrap(parse_lev_get_status)},
  };
  for (const auto& info : rpc::all()) {
    const auto fields = rpc::fields_of(info.returns);
    auto it = parsers.find(info.number);
    if (fields.empty()) {
      EXPECT_EQ(it, parsers.end()) << info.name << " returns only its rc";
      EXPECT_TRUE(parse_rc_only(reply{0, 0, 0, {}})) << info.name;
      continue;
    }
    ASSERT_NE(it, parsers.end()) << info.name;
    reply full{0, 0, 0, {}};
    for (const auto& f : fields) full.params.push_back(sample_token(f.type));
    boost::system::error_code ec;
    EXPECT_TRUE(it->second(full, ec)) << info.name << ": " << ec.message();
    reply short_by_one = full;
    short_by_one.params.pop_back();
    ec = {};
    EXPECT_FALSE(it->second(short_by_one, ec)) << info.name;
    EXPECT_EQ(ec, client_errc::missing_params) << info.name;
    reply extra = full;  // newer firmware may append fields: accepted
    extra.params.push_back("0");
    EXPECT_TRUE(it->second(extra, ec)) << info.name;
  }
}

TEST(RpcTable, NamesAndNumbers) {
  EXPECT_EQ(rpc::name_of(2167), "TMC_GetFullMeas");
  EXPECT_EQ(rpc::parse("tmc_getfullmeas"), 2167u);
  EXPECT_EQ(rpc::parse("31002"), 31002u);
  EXPECT_EQ(rpc::parse("99999"), 99999u);  // any number passes through
  EXPECT_FALSE(rpc::parse("NoSuchRpc"));
  EXPECT_FALSE(rpc::parse("12x"));
  EXPECT_TRUE(rpc::name_of(4242).empty());
  // The vendor extensions stay outside the published subsystem ranges (all below 24000).
  for (std::uint32_t n : {rpc::gyr_start_north_seek, rpc::gyr_get_north_seek_result,
                          rpc::lev_get_status, rpc::lev_start_levelling}) {
    EXPECT_GT(n, 30000u);
  }
}

}  // namespace
}  // namespace gyrorts::geocom

// errc.hpp: GeoCOM return codes (GeoCOM's own numbers) and the client's codes, as error categories.
#pragma once

#include "drivers/instrument.hpp"
#include "drivers/instrument_error.hpp"

#include <boost/system/error_code.hpp>

#include <string_view>
#include <type_traits>

namespace gyrorts::geocom {

using drivers::severity;

// GeoCOM return codes (GRC_*), numbers as published. `rc_category()` knows their names, messages
// and severities; a code not listed here still round-trips (its name is "GRC_UNKNOWN").
enum class errc : int {
  ok = 0,
  undefined = 1,
  ivparam = 2,
  ivresult = 3,
  fatal = 4,
  not_impl = 5,
  time_out = 6,
  set_incompl = 7,
  abort = 8,
  nomemory = 9,
  notinit = 10,
  shut_down = 12,
  sysbusy = 13,
  hwfailure = 14,
  abort_appl = 15,
  low_power = 16,
  ivversion = 17,
  batt_empty = 18,
  no_event = 20,
  out_of_temp = 21,
  instrument_tilt = 22,
  com_setting = 23,
  no_action = 24,
  sleep_mode = 25,
  notok = 26,
  na = 27,
  overflow = 28,
  stopped = 29,
  ang_error = 257,
  ang_incl_error = 258,
  ang_bad_acc = 259,
  ang_bad_angle_acc = 260,
  ang_bad_inclin_acc = 261,
  ang_write_protected = 266,
  ang_out_of_range = 267,
  ang_ir_occured = 268,
  ang_hz_moved = 269,
  ang_os_error = 270,
  ang_data_error = 271,
  ang_peak_cnt_ufl = 272,
  ang_time_out = 273,
  ang_too_many_expos = 274,
  ang_pix_ctrl_err = 275,
  ang_max_pos_skip = 276,
  ang_max_neg_skip = 277,
  ang_exp_limit = 278,
  ang_under_exposure = 279,
  ang_over_exposure = 280,
  ang_tmany_peaks = 300,
  ang_tless_peaks = 301,
  ang_peak_too_slim = 302,
  ang_peak_too_wide = 303,
  ang_bad_peakdiff = 304,
  ang_under_exp_pict = 305,
  ang_peaks_inhomogen = 306,
  ang_no_decod_poss = 307,
  ang_unstable_decod = 308,
  ang_tless_fpeaks = 309,
  ata_not_ready = 512,
  ata_no_result = 513,
  ata_several_targets = 514,
  ata_big_spot = 515,
  ata_background = 516,
  ata_no_targets = 517,
  ata_not_accurat = 518,
  ata_spot_on_edge = 519,
  ata_blooming = 522,
  ata_not_busy = 523,
  ata_strange_light = 524,
  ata_v24_fail = 525,
  ata_decode_error = 526,
  ata_hz_fail = 527,
  ata_v_fail = 528,
  ata_hz_strange_l = 529,
  ata_v_strange_l = 530,
  ata_sldr_transfer_pending = 531,
  ata_sldr_transfer_illegal = 532,
  ata_sldr_data_error = 533,
  ata_sldr_chk_sum_error = 534,
  ata_sldr_address_error = 535,
  ata_sldr_inv_loadfile = 536,
  ata_sldr_unsupported = 537,
  ata_ps_not_ready = 538,
  ata_atr_system_err = 539,
  edm_system_err = 769,
  edm_invalid_command = 770,
  edm_boom_err = 771,
  edm_sign_low_err = 772,
  edm_dil_err = 773,
  edm_sign_high_err = 774,
  edm_timeout = 775,
  edm_flukt_err = 776,
  edm_fmot_err = 777,
  edm_dev_not_installed = 778,
  edm_not_found = 779,
  edm_error_received = 780,
  edm_missing_srvpwd = 781,
  edm_invalid_answer = 782,
  edm_send_err = 783,
  edm_receive_err = 784,
  edm_internal_err = 785,
  edm_busy = 786,
  edm_no_measactivity = 787,
  edm_chksum_err = 788,
  edm_init_or_stop_err = 789,
  edm_srl_not_available = 790,
  edm_meas_aborted = 791,
  edm_sldr_transfer_pending = 798,
  edm_sldr_transfer_illegal = 799,
  edm_sldr_data_error = 800,
  edm_sldr_chk_sum_error = 801,
  edm_sldr_addr_error = 802,
  edm_sldr_inv_loadfile = 803,
  edm_sldr_unsupported = 804,
  edm_unknow_err = 808,
  edm_distrange_err = 818,
  edm_signtonoise_err = 819,
  edm_noisehigh_err = 820,
  edm_pwd_notset = 821,
  edm_action_no_more_valid = 822,
  edm_multrg_err = 823,
  tmc_no_full_correction = 1283,
  tmc_accuracy_guarantee = 1284,
  tmc_angle_ok = 1285,
  tmc_angle_not_full_corr = 1288,
  tmc_angle_no_acc_guaranty = 1289,
  tmc_angle_error = 1290,
  tmc_dist_ppm = 1291,
  tmc_dist_error = 1292,
  tmc_busy = 1293,
  tmc_signal_error = 1294,
  mot_unready = 1792,
  mot_busy = 1793,
  mot_not_oconst = 1794,
  mot_not_config = 1795,
  mot_not_posit = 1796,
  mot_not_service = 1797,
  mot_not_busy = 1798,
  mot_not_lock = 1799,
  mot_not_spiral = 1800,
  bmm_xfer_pending = 2305,
  bmm_no_xfer_open = 2306,
  bmm_unknown_charset = 2307,
  bmm_not_installed = 2308,
  bmm_already_exist = 2309,
  bmm_cant_delete = 2310,
  bmm_mem_error = 2311,
  bmm_charset_used = 2312,
  bmm_charset_saved = 2313,
  bmm_invalid_adr = 2314,
  bmm_cancelandadr_error = 2315,
  bmm_invalid_size = 2316,
  bmm_cancelandinvsize_error = 2317,
  bmm_all_group_occ = 2318,
  bmm_cant_del_layers = 2319,
  bmm_unknown_layer = 2320,
  bmm_invalid_layerlen = 2321,
  com_ero = 3072,
  com_cant_encode = 3073,
  com_cant_decode = 3074,
  com_cant_send = 3075,
  com_cant_recv = 3076,
  com_timedout = 3077,
  com_wrong_format = 3078,
  com_ver_mismatch = 3079,
  com_cant_decode_req = 3080,
  com_proc_unavail = 3081,
  com_cant_encode_rep = 3082,
  com_system_err = 3083,
  com_failed = 3085,
  com_no_binary = 3086,
  com_intr = 3087,
  com_requires_8dbits = 3090,
  com_tr_id_mismatch = 3093,
  com_not_geocom = 3094,
  com_unknown_port = 3095,
  com_connect_failed = 3099,
  com_overrun = 3100,
  com_srvr_rx_checksum_error = 3101,
  com_clnt_rx_checksum_error = 3102,
  com_port_not_available = 3103,
  com_port_not_open = 3104,
  com_no_partner = 3105,
  com_ero_not_started = 3106,
  com_cons_req = 3107,
  com_srvr_is_sleeping = 3108,
  com_srvr_is_off = 3109,
  com_no_checksum = 3110,
  aut_timeout = 8704,
  aut_detent_error = 8705,
  aut_angle_error = 8706,
  aut_motor_error = 8707,
  aut_incacc = 8708,
  aut_dev_error = 8709,
  aut_no_target = 8710,
  aut_multiple_targets = 8711,
  aut_bad_environment = 8712,
  aut_detector_error = 8713,
  aut_not_enabled = 8714,
  aut_calacc = 8715,
  aut_accuracy = 8716,
  aut_dist_started = 8717,
  aut_supply_too_high = 8718,
  aut_supply_too_low = 8719,
  aut_no_working_area = 8720,
  aut_array_full = 8721,
  aut_no_data = 8722,
  aut_sidecover_err = 8723,
  aut_out_of_sync = 8724,
  aut_no_lock = 8725,
  kdm_not_available = 12544,
  ftr_fileaccess = 13056,
  ftr_wrongfileblocknumber = 13057,
  ftr_notenoughspace = 13058,
  ftr_invalidinput = 13059,
  ftr_missingsetup = 13060,
};

// The category of GeoCOM return codes: value() is the GeoCOM number.
const boost::system::error_category& rc_category() noexcept;
boost::system::error_code make_error_code(errc code) noexcept;
inline boost::system::error_code make_rc_error(int rc) noexcept {
  return {rc, rc_category()};
}

// "GRC_AUT_NO_TARGET" for 8710; "GRC_UNKNOWN" for numbers not in the published list.
std::string_view rc_name(int rc) noexcept;
// ok for 0; warning for codes whose reply still carries valid data (1283, 1284, 1285, 1288,
// 1289, 8708, 8716, 8717); error for everything else.
severity rc_severity(int rc) noexcept;
// True when `rc` is a published code (in the table above).
bool rc_known(int rc) noexcept;
// True for the warnings whose reply has valid angles but no valid distance: 1285
// TMC_ANGLE_OK, 1288 TMC_ANGLE_NOT_FULL_CORR and 1289 TMC_ANGLE_NO_ACC_GUARANTY.
constexpr bool rc_angles_only(int rc) noexcept {
  return rc == 1285 || rc == 1288 || rc == 1289;
}

// Failures of the codec and the client that are not GeoCOM return codes.
enum class client_errc : int {
  not_geocom = 1,  // the line is not a GeoCOM request or reply
  malformed,       // header or parameter syntax is wrong
  bad_value,       // a parameter does not decode as the type the RPC has there
  missing_params,  // the rc says data follows, but fewer parameters came
  crc_mismatch,    // the CRC-16 field does not match the message
  line_too_long,   // more than the framer's limit without a line end
  trid_mismatch,   // a reply to another transaction (stale) -- internal, never returned
  timeout,         // no reply within the request's timeout
  link_down,       // the connection closed or failed (also mid-reply)
  not_connected,   // no link: connect() first, or reconnecting
  connect_failed,  // could not open the TCP connection or the serial device
  busy,            // another request is in flight on this client
  unknown_rpc,     // name or number not known to the RPC table
  vendor_failed,   // a vendor extension reported the state "failed"
};

const boost::system::error_category& client_category() noexcept;
boost::system::error_code make_error_code(client_errc code) noexcept;

// What a return code or a client code means to anyone above the driver: each category's
// default_error_condition() maps through these, so `ec == drivers::instrument_condition::busy`
// holds for GRC_TMC_BUSY as for GRC_MOT_BUSY. Codes not listed in docs/geocom.md ("Error
// conditions") are instrument faults.
drivers::instrument_condition rc_condition(int rc) noexcept;
drivers::instrument_condition client_condition(client_errc code) noexcept;

}  // namespace gyrorts::geocom

namespace boost::system {
template <>
struct is_error_code_enum<gyrorts::geocom::errc> : std::true_type {};
template <>
struct is_error_code_enum<gyrorts::geocom::client_errc> : std::true_type {};
}  // namespace boost::system

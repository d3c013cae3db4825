// errc.cpp: the GeoCOM return code table (names, messages, severities) and the two categories.
#include "drivers/geocom/errc.hpp"

#include <algorithm>
#include <iterator>
#include <string>

namespace gyrorts::geocom {
namespace {

struct rc_entry {
  int code;
  const char* name;
  const char* message;
  severity level;
};

// Sorted by code, so lookups are a binary search.
constexpr rc_entry rc_table[] = {
    {0, "GRC_OK", "execution successful", severity::ok},
    {1, "GRC_UNDEFINED", "undefined error", severity::error},
    {2, "GRC_IVPARAM", "invalid parameter", severity::error},
    {3, "GRC_IVRESULT", "invalid result", severity::error},
    {4, "GRC_FATAL", "fatal error", severity::error},
    {5, "GRC_NOT_IMPL", "not implemented", severity::error},
    {6, "GRC_TIME_OUT", "function execution timed out", severity::error},
    {7, "GRC_SET_INCOMPL", "parameter setup incomplete", severity::error},
    {8, "GRC_ABORT", "function execution aborted", severity::error},
    {9, "GRC_NOMEMORY", "fatal error: not enough memory", severity::error},
    {10, "GRC_NOTINIT", "fatal error: subsystem not initialised", severity::error},
    {12, "GRC_SHUT_DOWN", "subsystem is down", severity::error},
    {13, "GRC_SYSBUSY", "system busy", severity::error},
    {14, "GRC_HWFAILURE", "fatal error: hardware failure", severity::error},
    {15, "GRC_ABORT_APPL", "execution of application aborted", severity::error},
    {16, "GRC_LOW_POWER", "operation aborted: insufficient power supply", severity::error},
    {17, "GRC_IVVERSION", "invalid version of file", severity::error},
    {18, "GRC_BATT_EMPTY", "battery empty", severity::error},
    {20, "GRC_NO_EVENT", "no event pending", severity::error},
    {21, "GRC_OUT_OF_TEMP", "out of temperature range", severity::error},
    {22, "GRC_INSTRUMENT_TILT", "instrument tilting out of range", severity::error},
    {23, "GRC_COM_SETTING", "communication error", severity::error},
    {24, "GRC_NO_ACTION", "no action", severity::error},
    {25, "GRC_SLEEP_MODE", "instrument went into sleep mode", severity::error},
    {26, "GRC_NOTOK", "function not successfully completed", severity::error},
    {27, "GRC_NA", "not available (licence key missing)", severity::error},
    {28, "GRC_OVERFLOW", "overflow error", severity::error},
    {29, "GRC_STOPPED", "system or subsystem has been stopped", severity::error},
    {257, "GRC_ANG_ERROR", "angle error", severity::error},
    {258, "GRC_ANG_INCL_ERROR", "inclination error", severity::error},
    {259, "GRC_ANG_BAD_ACC", "bad accuracy", severity::error},
    {260, "GRC_ANG_BAD_ANGLE_ACC", "bad angle accuracy", severity::error},
    {261, "GRC_ANG_BAD_INCLIN_ACC", "bad inclination accuracy", severity::error},
    {266, "GRC_ANG_WRITE_PROTECTED", "write access not allowed", severity::error},
    {267, "GRC_ANG_OUT_OF_RANGE", "data out of range", severity::error},
    {268, "GRC_ANG_IR_OCCURED", "function aborted due to interrupt", severity::error},
    {269, "GRC_ANG_HZ_MOVED", "hz moved during incline measurement", severity::error},
    {270, "GRC_ANG_OS_ERROR", "operating system error", severity::error},
    {271, "GRC_ANG_DATA_ERROR", "overflow at parameter values", severity::error},
    {272, "GRC_ANG_PEAK_CNT_UFL", "not enough peaks", severity::error},
    {273, "GRC_ANG_TIME_OUT", "reading timeout", severity::error},
    {274, "GRC_ANG_TOO_MANY_EXPOS", "too many exposures wanted", severity::error},
    {275, "GRC_ANG_PIX_CTRL_ERR", "picture height out of range", severity::error},
    {276, "GRC_ANG_MAX_POS_SKIP", "positive exposure dynamic overflow", severity::error},
    {277, "GRC_ANG_MAX_NEG_SKIP", "negative exposure dynamic overflow", severity::error},
    {278, "GRC_ANG_EXP_LIMIT", "exposure time overflow", severity::error},
    {279, "GRC_ANG_UNDER_EXPOSURE", "picture under-exposed", severity::error},
    {280, "GRC_ANG_OVER_EXPOSURE", "picture over-exposed", severity::error},
    {300, "GRC_ANG_TMANY_PEAKS", "too many peaks detected", severity::error},
    {301, "GRC_ANG_TLESS_PEAKS", "too few peaks detected", severity::error},
    {302, "GRC_ANG_PEAK_TOO_SLIM", "peak too slim", severity::error},
    {303, "GRC_ANG_PEAK_TOO_WIDE", "peak too wide", severity::error},
    {304, "GRC_ANG_BAD_PEAKDIFF", "bad peak difference", severity::error},
    {305, "GRC_ANG_UNDER_EXP_PICT", "too low peak amplitude", severity::error},
    {306, "GRC_ANG_PEAKS_INHOMOGEN", "inhomogeneous peak amplitudes", severity::error},
    {307, "GRC_ANG_NO_DECOD_POSS", "no peak decoding possible", severity::error},
    {308, "GRC_ANG_UNSTABLE_DECOD", "peak decoding not stable", severity::error},
    {309, "GRC_ANG_TLESS_FPEAKS", "not enough valid fine peaks", severity::error},
    {512, "GRC_ATA_NOT_READY", "ATR system not initialised", severity::error},
    {513, "GRC_ATA_NO_RESULT", "no ATR result available", severity::error},
    {514, "GRC_ATA_SEVERAL_TARGETS", "several targets detected", severity::error},
    {515, "GRC_ATA_BIG_SPOT", "spot too big for analysis", severity::error},
    {516, "GRC_ATA_BACKGROUND", "background brightness too high", severity::error},
    {517, "GRC_ATA_NO_TARGETS", "no targets detected", severity::error},
    {518, "GRC_ATA_NOT_ACCURAT", "accuracy worse than asked for", severity::error},
    {519, "GRC_ATA_SPOT_ON_EDGE", "spot on the edge of the sensor", severity::error},
    {522, "GRC_ATA_BLOOMING", "blooming or spot on edge detected", severity::error},
    {523, "GRC_ATA_NOT_BUSY", "ATR is not in a continuous mode", severity::error},
    {524, "GRC_ATA_STRANGE_LIGHT", "not the spot of the own target illuminator", severity::error},
    {525, "GRC_ATA_V24_FAIL", "communication error to sensor (ATR)", severity::error},
    {526, "GRC_ATA_DECODE_ERROR", "decode error", severity::error},
    {527, "GRC_ATA_HZ_FAIL", "no spot detected in hz direction", severity::error},
    {528, "GRC_ATA_V_FAIL", "no spot detected in v direction", severity::error},
    {529, "GRC_ATA_HZ_STRANGE_L", "strange light in hz direction", severity::error},
    {530, "GRC_ATA_V_STRANGE_L", "strange light in v direction", severity::error},
    {531, "GRC_ATA_SLDR_TRANSFER_PENDING", "ATR: transfer pending", severity::error},
    {532, "GRC_ATA_SLDR_TRANSFER_ILLEGAL", "ATR: illegal transfer", severity::error},
    {533, "GRC_ATA_SLDR_DATA_ERROR", "ATR: data error", severity::error},
    {534, "GRC_ATA_SLDR_CHK_SUM_ERROR", "ATR: checksum error", severity::error},
    {535, "GRC_ATA_SLDR_ADDRESS_ERROR", "ATR: address error", severity::error},
    {536, "GRC_ATA_SLDR_INV_LOADFILE", "ATR: invalid load file", severity::error},
    {537, "GRC_ATA_SLDR_UNSUPPORTED", "ATR: unsupported", severity::error},
    {538, "GRC_ATA_PS_NOT_READY", "PowerSearch system not ready", severity::error},
    {539, "GRC_ATA_ATR_SYSTEM_ERR", "ATR system error", severity::error},
    {769, "GRC_EDM_SYSTEM_ERR", "fatal EDM sensor error", severity::error},
    {770, "GRC_EDM_INVALID_COMMAND", "invalid EDM command", severity::error},
    {771, "GRC_EDM_BOOM_ERR", "boomerang error", severity::error},
    {772, "GRC_EDM_SIGN_LOW_ERR", "signal too low", severity::error},
    {773, "GRC_EDM_DIL_ERR", "DIL error", severity::error},
    {774, "GRC_EDM_SIGN_HIGH_ERR", "signal too high", severity::error},
    {775, "GRC_EDM_TIMEOUT", "EDM timeout", severity::error},
    {776, "GRC_EDM_FLUKT_ERR", "signal fluctuation", severity::error},
    {777, "GRC_EDM_FMOT_ERR", "filter motor defective", severity::error},
    {778, "GRC_EDM_DEV_NOT_INSTALLED", "device not installed", severity::error},
    {779, "GRC_EDM_NOT_FOUND", "EDM not found", severity::error},
    {780, "GRC_EDM_ERROR_RECEIVED", "EDM returned an error", severity::error},
    {781, "GRC_EDM_MISSING_SRVPWD", "no service password", severity::error},
    {782, "GRC_EDM_INVALID_ANSWER", "invalid EDM answer", severity::error},
    {783, "GRC_EDM_SEND_ERR", "EDM send error", severity::error},
    {784, "GRC_EDM_RECEIVE_ERR", "EDM receive error", severity::error},
    {785, "GRC_EDM_INTERNAL_ERR", "EDM internal error", severity::error},
    {786, "GRC_EDM_BUSY", "EDM busy", severity::error},
    {787, "GRC_EDM_NO_MEASACTIVITY", "no EDM measurement activity started", severity::error},
    {788, "GRC_EDM_CHKSUM_ERR", "EDM checksum error", severity::error},
    {789, "GRC_EDM_INIT_OR_STOP_ERR", "EDM init or stop error", severity::error},
    {790, "GRC_EDM_SRL_NOT_AVAILABLE", "red laser not available", severity::error},
    {791, "GRC_EDM_MEAS_ABORTED", "EDM measurement aborted", severity::error},
    {798, "GRC_EDM_SLDR_TRANSFER_PENDING", "EDM: transfer pending", severity::error},
    {799, "GRC_EDM_SLDR_TRANSFER_ILLEGAL", "EDM: illegal transfer", severity::error},
    {800, "GRC_EDM_SLDR_DATA_ERROR", "EDM: data error", severity::error},
    {801, "GRC_EDM_SLDR_CHK_SUM_ERROR", "EDM: checksum error", severity::error},
    {802, "GRC_EDM_SLDR_ADDR_ERROR", "EDM: address error", severity::error},
    {803, "GRC_EDM_SLDR_INV_LOADFILE", "EDM: invalid load file", severity::error},
    {804, "GRC_EDM_SLDR_UNSUPPORTED", "EDM: unsupported", severity::error},
    {808, "GRC_EDM_UNKNOW_ERR", "unknown EDM error", severity::error},
    {818, "GRC_EDM_DISTRANGE_ERR", "distance out of range", severity::error},
    {819, "GRC_EDM_SIGNTONOISE_ERR", "signal-to-noise too low", severity::error},
    {820, "GRC_EDM_NOISEHIGH_ERR", "noise too high", severity::error},
    {821, "GRC_EDM_PWD_NOTSET", "password not set", severity::error},
    {822, "GRC_EDM_ACTION_NO_MORE_VALID", "action no longer valid", severity::error},
    {823, "GRC_EDM_MULTRG_ERR", "multiple targets in EDM beam", severity::error},
    {1283, "GRC_TMC_NO_FULL_CORRECTION", "warning: measurement without full correction",
     severity::warning},
    {1284, "GRC_TMC_ACCURACY_GUARANTEE", "info: accuracy cannot be guaranteed", severity::warning},
    {1285, "GRC_TMC_ANGLE_OK", "warning: only angles measured", severity::warning},
    {1288, "GRC_TMC_ANGLE_NOT_FULL_CORR", "warning: angles without full correction",
     severity::warning},
    {1289, "GRC_TMC_ANGLE_NO_ACC_GUARANTY", "info: angle accuracy cannot be guaranteed",
     severity::warning},
    {1290, "GRC_TMC_ANGLE_ERROR", "no angle measurement", severity::error},
    {1291, "GRC_TMC_DIST_PPM", "wrong ppm setting", severity::error},
    {1292, "GRC_TMC_DIST_ERROR", "distance measurement not done (no target, not aimed)",
     severity::error},
    {1293, "GRC_TMC_BUSY", "TMC busy", severity::error},
    {1294, "GRC_TMC_SIGNAL_ERROR", "signal too weak or too strong", severity::error},
    {1792, "GRC_MOT_UNREADY", "motorisation not ready", severity::error},
    {1793, "GRC_MOT_BUSY", "motorisation busy", severity::error},
    {1794, "GRC_MOT_NOT_OCONST", "not in velocity mode", severity::error},
    {1795, "GRC_MOT_NOT_CONFIG", "motorisation not configured", severity::error},
    {1796, "GRC_MOT_NOT_POSIT", "not in posit mode", severity::error},
    {1797, "GRC_MOT_NOT_SERVICE", "not in service mode", severity::error},
    {1798, "GRC_MOT_NOT_BUSY", "motorisation not busy", severity::error},
    {1799, "GRC_MOT_NOT_LOCK", "not in tracking mode", severity::error},
    {1800, "GRC_MOT_NOT_SPIRAL", "not in spiral mode", severity::error},
    {2305, "GRC_BMM_XFER_PENDING", "loading process already opened", severity::error},
    {2306, "GRC_BMM_NO_XFER_OPEN", "transfer not opened", severity::error},
    {2307, "GRC_BMM_UNKNOWN_CHARSET", "unknown character set", severity::error},
    {2308, "GRC_BMM_NOT_INSTALLED", "display module not present", severity::error},
    {2309, "GRC_BMM_ALREADY_EXIST", "character set already exists", severity::error},
    {2310, "GRC_BMM_CANT_DELETE", "character set cannot be deleted", severity::error},
    {2311, "GRC_BMM_MEM_ERROR", "memory cannot be allocated", severity::error},
    {2312, "GRC_BMM_CHARSET_USED", "character set still used", severity::error},
    {2313, "GRC_BMM_CHARSET_SAVED", "character set cannot be deleted or is protected",
     severity::error},
    {2314, "GRC_BMM_INVALID_ADR", "attempt to copy a character block outside memory",
     severity::error},
    {2315, "GRC_BMM_CANCELANDADR_ERROR", "error during release of allocated memory",
     severity::error},
    {2316, "GRC_BMM_INVALID_SIZE", "number of bytes specified in header does not match",
     severity::error},
    {2317, "GRC_BMM_CANCELANDINVSIZE_ERROR", "allocated memory could not be released",
     severity::error},
    {2318, "GRC_BMM_ALL_GROUP_OCC", "all groups occupied", severity::error},
    {2319, "GRC_BMM_CANT_DEL_LAYERS", "layers cannot be deleted", severity::error},
    {2320, "GRC_BMM_UNKNOWN_LAYER", "required layer does not exist", severity::error},
    {2321, "GRC_BMM_INVALID_LAYERLEN", "layer length exceeds maximum", severity::error},
    {3072, "GRC_COM_ERO", "initiate extended runtime operation", severity::error},
    {3073, "GRC_COM_CANT_ENCODE", "cannot encode arguments in client", severity::error},
    {3074, "GRC_COM_CANT_DECODE", "cannot decode results in client", severity::error},
    {3075, "GRC_COM_CANT_SEND", "hardware error while sending", severity::error},
    {3076, "GRC_COM_CANT_RECV", "hardware error while receiving", severity::error},
    {3077, "GRC_COM_TIMEDOUT", "request timed out", severity::error},
    {3078, "GRC_COM_WRONG_FORMAT", "packet format error", severity::error},
    {3079, "GRC_COM_VER_MISMATCH", "version mismatch between client and server", severity::error},
    {3080, "GRC_COM_CANT_DECODE_REQ", "cannot decode arguments in server", severity::error},
    {3081, "GRC_COM_PROC_UNAVAIL", "unknown RPC, procedure ID invalid", severity::error},
    {3082, "GRC_COM_CANT_ENCODE_REP", "cannot encode results in server", severity::error},
    {3083, "GRC_COM_SYSTEM_ERR", "unspecified generic system error", severity::error},
    {3085, "GRC_COM_FAILED", "unspecified error", severity::error},
    {3086, "GRC_COM_NO_BINARY", "binary protocol not available", severity::error},
    {3087, "GRC_COM_INTR", "call interrupted", severity::error},
    {3090, "GRC_COM_REQUIRES_8DBITS", "protocol needs 8 data bits", severity::error},
    {3093, "GRC_COM_TR_ID_MISMATCH", "transaction ID mismatch", severity::error},
    {3094, "GRC_COM_NOT_GEOCOM", "protocol not recognisable", severity::error},
    {3095, "GRC_COM_UNKNOWN_PORT", "invalid port address", severity::error},
    {3099, "GRC_COM_CONNECT_FAILED", "connection failed", severity::error},
    {3100, "GRC_COM_OVERRUN", "receive overrun", severity::error},
    {3101, "GRC_COM_SRVR_RX_CHECKSUM_ERROR", "checksum received at server is wrong",
     severity::error},
    {3102, "GRC_COM_CLNT_RX_CHECKSUM_ERROR", "checksum received at client is wrong",
     severity::error},
    {3103, "GRC_COM_PORT_NOT_AVAILABLE", "port not available", severity::error},
    {3104, "GRC_COM_PORT_NOT_OPEN", "port not opened", severity::error},
    {3105, "GRC_COM_NO_PARTNER", "unable to find the instrument", severity::error},
    {3106, "GRC_COM_ERO_NOT_STARTED", "extended runtime operation could not be started",
     severity::error},
    {3107, "GRC_COM_CONS_REQ", "consecutive requests", severity::error},
    {3108, "GRC_COM_SRVR_IS_SLEEPING", "instrument has gone to sleep", severity::error},
    {3109, "GRC_COM_SRVR_IS_OFF", "instrument has shut down", severity::error},
    {3110, "GRC_COM_NO_CHECKSUM", "no checksum in ASCII protocol available", severity::error},
    {8704, "GRC_AUT_TIMEOUT", "position not reached (timeout)", severity::error},
    {8705, "GRC_AUT_DETENT_ERROR", "positioning not possible due to mounted EDM", severity::error},
    {8706, "GRC_AUT_ANGLE_ERROR", "angle measurement error", severity::error},
    {8707, "GRC_AUT_MOTOR_ERROR", "motorisation error", severity::error},
    {8708, "GRC_AUT_INCACC", "position not exactly reached", severity::warning},
    {8709, "GRC_AUT_DEV_ERROR", "deviation measurement error", severity::error},
    {8710, "GRC_AUT_NO_TARGET", "no target detected", severity::error},
    {8711, "GRC_AUT_MULTIPLE_TARGETS", "multiple targets detected", severity::error},
    {8712, "GRC_AUT_BAD_ENVIRONMENT", "bad environment conditions", severity::error},
    {8713, "GRC_AUT_DETECTOR_ERROR", "error in target acquisition", severity::error},
    {8714, "GRC_AUT_NOT_ENABLED", "target acquisition not enabled", severity::error},
    {8715, "GRC_AUT_CALACC", "ATR calibration failed", severity::error},
    {8716, "GRC_AUT_ACCURACY", "target position not exactly reached", severity::warning},
    {8717, "GRC_AUT_DIST_STARTED", "info: distance measurement has been started",
     severity::warning},
    {8718, "GRC_AUT_SUPPLY_TOO_HIGH", "external supply voltage too high", severity::error},
    {8719, "GRC_AUT_SUPPLY_TOO_LOW", "supply voltage too low", severity::error},
    {8720, "GRC_AUT_NO_WORKING_AREA", "working area not set", severity::error},
    {8721, "GRC_AUT_ARRAY_FULL", "PowerSearch data array is full", severity::error},
    {8722, "GRC_AUT_NO_DATA", "no data available", severity::error},
    {8723, "GRC_AUT_SIDECOVER_ERR", "motion blocked by the side cover", severity::error},
    {8724, "GRC_AUT_OUT_OF_SYNC", "angle requested for a time not in the collection",
     severity::error},
    {8725, "GRC_AUT_NO_LOCK", "lock mode not allowed", severity::error},
    {12544, "GRC_KDM_NOT_AVAILABLE", "keyboard/display not available", severity::error},
    {13056, "GRC_FTR_FILEACCESS", "file access error", severity::error},
    {13057, "GRC_FTR_WRONGFILEBLOCKNUMBER", "wrong file block number", severity::error},
    {13058, "GRC_FTR_NOTENOUGHSPACE", "not enough space on device", severity::error},
    {13059, "GRC_FTR_INVALIDINPUT", "invalid input", severity::error},
    {13060, "GRC_FTR_MISSINGSETUP", "missing setup", severity::error},
};

static_assert(std::is_sorted(std::begin(rc_table), std::end(rc_table),
                             [](const rc_entry& a, const rc_entry& b) { return a.code < b.code; }),
              "the return code table must be sorted by code");

const rc_entry* find_rc(int rc) noexcept {
  const rc_entry* end = std::end(rc_table);
  const rc_entry* it = std::lower_bound(
      std::begin(rc_table), end, rc, [](const rc_entry& e, int value) { return e.code < value; });
  if (it == end || it->code != rc) return nullptr;
  return it;
}

// Boost's error_category has a public non-virtual destructor; the categories are never deleted
// through a base pointer (they are function-local statics).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class rc_category_impl final : public boost::system::error_category {
 public:
  const char* name() const noexcept override { return "geocom"; }
  std::string message(int rc) const override {
    const rc_entry* e = find_rc(rc);
    if (e == nullptr) return "GeoCOM return code " + std::to_string(rc);
    return std::string(e->name) + ": " + e->message;
  }
  boost::system::error_condition default_error_condition(int rc) const noexcept override {
    if (rc == 0) return {0, drivers::instrument_category()};
    return drivers::make_error_condition(rc_condition(rc));
  }
};

class client_category_impl final : public boost::system::error_category {
 public:
  const char* name() const noexcept override { return "geocom.client"; }
  std::string message(int code) const override {
    switch (static_cast<client_errc>(code)) {
      case client_errc::not_geocom:
        return "not a GeoCOM message";
      case client_errc::malformed:
        return "malformed GeoCOM message";
      case client_errc::bad_value:
        return "parameter does not decode as the expected type";
      case client_errc::missing_params:
        return "reply carries fewer parameters than the RPC returns";
      case client_errc::crc_mismatch:
        return "CRC-16 field does not match the message";
      case client_errc::line_too_long:
        return "line exceeds the framer's length limit";
      case client_errc::trid_mismatch:
        return "reply belongs to another transaction";
      case client_errc::timeout:
        return "no reply within the request timeout";
      case client_errc::link_down:
        return "link to the instrument dropped";
      case client_errc::not_connected:
        return "not connected to the instrument";
      case client_errc::connect_failed:
        return "could not connect to the instrument";
      case client_errc::busy:
        return "another request is in flight";
      case client_errc::unknown_rpc:
        return "unknown RPC";
      case client_errc::vendor_failed:
        return "vendor extension reported failure";
    }
    return "geocom client error " + std::to_string(code);
  }
  boost::system::error_condition default_error_condition(int code) const noexcept override {
    return drivers::make_error_condition(client_condition(static_cast<client_errc>(code)));
  }
};

#pragma GCC diagnostic pop

}  // namespace

const boost::system::error_category& rc_category() noexcept {
  static const rc_category_impl instance;
  return instance;
}

const boost::system::error_category& client_category() noexcept {
  static const client_category_impl instance;
  return instance;
}

boost::system::error_code make_error_code(errc code) noexcept {
  return {static_cast<int>(code), rc_category()};
}

boost::system::error_code make_error_code(client_errc code) noexcept {
  return {static_cast<int>(code), client_category()};
}

std::string_view rc_name(int rc) noexcept {
  const rc_entry* e = find_rc(rc);
  return e == nullptr ? std::string_view("GRC_UNKNOWN") : std::string_view(e->name);
}

severity rc_severity(int rc) noexcept {
  if (rc == 0) return severity::ok;
  const rc_entry* e = find_rc(rc);
  return e == nullptr ? severity::error : e->level;
}

drivers::instrument_condition rc_condition(int rc) noexcept {
  using c = drivers::instrument_condition;
  switch (static_cast<errc>(rc)) {
    case errc::shut_down:
    case errc::com_cant_send:
    case errc::com_cant_recv:
    case errc::com_unknown_port:
    case errc::com_connect_failed:
    case errc::com_port_not_available:
    case errc::com_port_not_open:
    case errc::com_no_partner:
    case errc::com_ero_not_started:
    case errc::com_srvr_is_sleeping:
    case errc::com_srvr_is_off:
      return c::link_lost;
    case errc::time_out:
    case errc::com_timedout:
      return c::timeout;
    case errc::sysbusy:
    case errc::ata_not_ready:
    case errc::ata_ps_not_ready:
    case errc::edm_busy:
    case errc::tmc_busy:
    case errc::mot_busy:
      return c::busy;
    // GRC_AUT_TIMEOUT is the ATR's own: the position was not reached, the prism not found in time.
    case errc::aut_timeout:
    case errc::aut_no_target:
    case errc::aut_no_lock:
    case errc::aut_accuracy:
    case errc::ata_no_result:
    case errc::ata_no_targets:
    case errc::mot_not_lock:
      return c::no_target;
    case errc::aut_multiple_targets:
    case errc::ata_several_targets:
      return c::several_targets;
    case errc::not_impl:
    case errc::na:
    case errc::com_proc_unavail:
    case errc::edm_dev_not_installed:
    case errc::edm_srl_not_available:
    case errc::bmm_not_installed:
    case errc::aut_not_enabled:
    case errc::kdm_not_available:
      return c::not_available;
    case errc::ivparam:
    case errc::instrument_tilt:
    case errc::overflow:
    case errc::ang_out_of_range:
    case errc::edm_distrange_err:
    case errc::aut_no_working_area:
      return c::out_of_range;
    default:
      return c::instrument_fault;
  }
}

drivers::instrument_condition client_condition(client_errc code) noexcept {
  using c = drivers::instrument_condition;
  switch (code) {
    case client_errc::timeout:
      return c::timeout;
    case client_errc::link_down:
    case client_errc::not_connected:
    case client_errc::connect_failed:
      return c::link_lost;
    case client_errc::busy:
      return c::busy;
    case client_errc::unknown_rpc:
      return c::not_available;
    default:
      return c::instrument_fault;
  }
}

bool rc_known(int rc) noexcept {
  return find_rc(rc) != nullptr;
}

}  // namespace gyrorts::geocom

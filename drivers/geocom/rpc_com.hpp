// rpc_com.hpp: typed COM_* and CSV_* RPCs (link check, double precision, versions, identity,
// power).
#pragma once

#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/typed_reply.hpp"

#include <cstdint>
#include <string>

namespace gyrorts::geocom {

// COM_NullProc 0: %R1Q,0: -> rc
request com_null_proc_request();

// COM_SetDoublePrecision 107: %R1Q,107:digits -> rc (digits right of the point, 0..15)
request com_set_double_precision_request(std::int64_t digits);

// COM_GetDoublePrecision 108: %R1Q,108: -> rc, digits
struct com_get_double_precision_reply {
  int rc = 0;
  std::int64_t digits = 0;
  friend bool operator==(const com_get_double_precision_reply&,
                         const com_get_double_precision_reply&) = default;
};
request com_get_double_precision_request();
result<com_get_double_precision_reply> parse_com_get_double_precision(const reply& message);
reply to_reply(const com_get_double_precision_reply& value);

// COM_GetSWVersion 110: %R1Q,110: -> rc, release, version, subversion
struct com_get_sw_version_reply {
  int rc = 0;
  std::int64_t release = 0;
  std::int64_t version = 0;
  std::int64_t subversion = 0;
  friend bool operator==(const com_get_sw_version_reply&,
                         const com_get_sw_version_reply&) = default;
};
request com_get_sw_version_request();
result<com_get_sw_version_reply> parse_com_get_sw_version(const reply& message);
reply to_reply(const com_get_sw_version_reply& value);

// CSV_GetInstrumentNo 5003: %R1Q,5003: -> rc, serial (long)
struct csv_get_instrument_no_reply {
  int rc = 0;
  std::int64_t serial = 0;
  friend bool operator==(const csv_get_instrument_no_reply&,
                         const csv_get_instrument_no_reply&) = default;
};
request csv_get_instrument_no_request();
result<csv_get_instrument_no_reply> parse_csv_get_instrument_no(const reply& message);
reply to_reply(const csv_get_instrument_no_reply& value);

// CSV_GetInstrumentName 5004: %R1Q,5004: -> rc, name (string)
struct csv_get_instrument_name_reply {
  int rc = 0;
  std::string name;
  friend bool operator==(const csv_get_instrument_name_reply&,
                         const csv_get_instrument_name_reply&) = default;
};
request csv_get_instrument_name_request();
result<csv_get_instrument_name_reply> parse_csv_get_instrument_name(const reply& message);
reply to_reply(const csv_get_instrument_name_reply& value);

// CSV_GetIntTemp 5011: %R1Q,5011: -> rc, temperature (double, degrees Celsius)
struct csv_get_int_temp_reply {
  int rc = 0;
  double celsius = 0.0;
  friend bool operator==(const csv_get_int_temp_reply&, const csv_get_int_temp_reply&) = default;
};
request csv_get_int_temp_request();
result<csv_get_int_temp_reply> parse_csv_get_int_temp(const reply& message);
reply to_reply(const csv_get_int_temp_reply& value);

// CSV_GetSWVersion 5034: %R1Q,5034: -> rc, release, version, subversion of the instrument's
// system software (its firmware; COM_GetSWVersion 110 is the GeoCOM interface's own release)
struct csv_get_sw_version_reply {
  int rc = 0;
  std::int64_t release = 0;
  std::int64_t version = 0;
  std::int64_t subversion = 0;
  friend bool operator==(const csv_get_sw_version_reply&,
                         const csv_get_sw_version_reply&) = default;
};
request csv_get_sw_version_request();
result<csv_get_sw_version_reply> parse_csv_get_sw_version(const reply& message);
reply to_reply(const csv_get_sw_version_reply& value);

// CSV_GetDeviceConfig 5035: %R1Q,5035: -> rc, accuracy class (TPS_DEVICE_CLASS), device type
// (TPS_DEVICE_TYPE, a bit set of fitted options: drivers/geocom/device_config.hpp)
struct csv_get_device_config_reply {
  int rc = 0;
  std::int64_t device_class = 0;
  std::int64_t device_type = 0;
  friend bool operator==(const csv_get_device_config_reply&,
                         const csv_get_device_config_reply&) = default;
};
request csv_get_device_config_request();
result<csv_get_device_config_reply> parse_csv_get_device_config(const reply& message);
reply to_reply(const csv_get_device_config_reply& value);

// CSV_CheckPower 5039: %R1Q,5039: -> rc, capacity (%), active source, suggested source
// (sources: 0 internal battery, 1 external)
struct csv_check_power_reply {
  int rc = 0;
  std::int64_t capacity_percent = 0;
  std::int64_t active_source = 0;
  std::int64_t suggested_source = 0;
  friend bool operator==(const csv_check_power_reply&, const csv_check_power_reply&) = default;
};
request csv_check_power_request();
result<csv_check_power_reply> parse_csv_check_power(const reply& message);
reply to_reply(const csv_check_power_reply& value);

}  // namespace gyrorts::geocom

// rpc_com.cpp: requests and reply parsers of the COM_* and CSV_* RPCs.
#include "drivers/geocom/rpc_com.hpp"

namespace gyrorts::geocom {

request com_null_proc_request() {
  return make_request(rpc::com_null_proc);
}

request com_set_double_precision_request(std::int64_t digits) {
  return make_request(rpc::com_set_double_precision, digits);
}

request com_get_double_precision_request() {
  return make_request(rpc::com_get_double_precision);
}

result<com_get_double_precision_reply> parse_com_get_double_precision(const reply& message) {
  auto v = read_params<std::int64_t>(message);
  if (!v) return fail<com_get_double_precision_reply>(v.error());
  return com_get_double_precision_reply{message.rc, std::get<0>(*v)};
}

reply to_reply(const com_get_double_precision_reply& value) {
  return make_reply(value.rc, value.digits);
}

request com_get_sw_version_request() {
  return make_request(rpc::com_get_sw_version);
}

result<com_get_sw_version_reply> parse_com_get_sw_version(const reply& message) {
  auto v = read_params<std::int64_t, std::int64_t, std::int64_t>(message);
  if (!v) return fail<com_get_sw_version_reply>(v.error());
  const auto& [release, version, subversion] = *v;
  return com_get_sw_version_reply{message.rc, release, version, subversion};
}

reply to_reply(const com_get_sw_version_reply& value) {
  return make_reply(value.rc, value.release, value.version, value.subversion);
}

request csv_get_instrument_no_request() {
  return make_request(rpc::csv_get_instrument_no);
}

result<csv_get_instrument_no_reply> parse_csv_get_instrument_no(const reply& message) {
  auto v = read_params<std::int64_t>(message);
  if (!v) return fail<csv_get_instrument_no_reply>(v.error());
  return csv_get_instrument_no_reply{message.rc, std::get<0>(*v)};
}

reply to_reply(const csv_get_instrument_no_reply& value) {
  return make_reply(value.rc, value.serial);
}

request csv_get_instrument_name_request() {
  return make_request(rpc::csv_get_instrument_name);
}

result<csv_get_instrument_name_reply> parse_csv_get_instrument_name(const reply& message) {
  auto v = read_params<std::string>(message);
  if (!v) return fail<csv_get_instrument_name_reply>(v.error());
  return csv_get_instrument_name_reply{message.rc, std::move(std::get<0>(*v))};
}

reply to_reply(const csv_get_instrument_name_reply& value) {
  return make_reply(value.rc, value.name);
}

request csv_get_int_temp_request() {
  return make_request(rpc::csv_get_int_temp);
}

result<csv_get_int_temp_reply> parse_csv_get_int_temp(const reply& message) {
  auto v = read_params<double>(message);
  if (!v) return fail<csv_get_int_temp_reply>(v.error());
  return csv_get_int_temp_reply{message.rc, std::get<0>(*v)};
}

reply to_reply(const csv_get_int_temp_reply& value) {
  return make_reply(value.rc, value.celsius);
}

request csv_get_sw_version_request() {
  return make_request(rpc::csv_get_sw_version);
}

result<csv_get_sw_version_reply> parse_csv_get_sw_version(const reply& message) {
  auto v = read_params<std::int64_t, std::int64_t, std::int64_t>(message);
  if (!v) return fail<csv_get_sw_version_reply>(v.error());
  const auto& [release, version, subversion] = *v;
  return csv_get_sw_version_reply{message.rc, release, version, subversion};
}

reply to_reply(const csv_get_sw_version_reply& value) {
  return make_reply(value.rc, value.release, value.version, value.subversion);
}

request csv_get_device_config_request() {
  return make_request(rpc::csv_get_device_config);
}

result<csv_get_device_config_reply> parse_csv_get_device_config(const reply& message) {
  auto v = read_params<std::int64_t, std::int64_t>(message);
  if (!v) return fail<csv_get_device_config_reply>(v.error());
  const auto& [device_class, device_type] = *v;
  return csv_get_device_config_reply{message.rc, device_class, device_type};
}

reply to_reply(const csv_get_device_config_reply& value) {
  return make_reply(value.rc, value.device_class, value.device_type);
}

request csv_check_power_request() {
  return make_request(rpc::csv_check_power);
}

result<csv_check_power_reply> parse_csv_check_power(const reply& message) {
  auto v = read_params<std::int64_t, std::int64_t, std::int64_t>(message);
  if (!v) return fail<csv_check_power_reply>(v.error());
  const auto& [capacity, active, suggested] = *v;
  return csv_check_power_reply{message.rc, capacity, active, suggested};
}

reply to_reply(const csv_check_power_reply& value) {
  return make_reply(value.rc, value.capacity_percent, value.active_source, value.suggested_source);
}

}  // namespace gyrorts::geocom

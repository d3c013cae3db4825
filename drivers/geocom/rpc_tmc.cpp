// rpc_tmc.cpp: requests and reply parsers of the TMC_* RPCs.
#include "drivers/geocom/rpc_tmc.hpp"

namespace gyrorts::geocom {
namespace {
std::int64_t code(auto value) {
  return static_cast<std::int64_t>(value);
}
using ms = std::chrono::milliseconds;
}  // namespace

request tmc_get_angle1_request(incline_prg mode) {
  return make_request(rpc::tmc_get_angle1, code(mode));
}

result<tmc_get_angle1_reply> parse_tmc_get_angle1(const reply& message) {
  auto v =
      read_params<double, double, double, ms, double, double, double, ms, std::int64_t>(message);
  if (!v) return fail<tmc_get_angle1_reply>(v.error());
  const auto& [hz, vz, acc, t_angle, cross, length, acc_incl, t_incl, face] = *v;
  return tmc_get_angle1_reply{message.rc, hz,     vz,       acc,    t_angle,
                              cross,      length, acc_incl, t_incl, face};
}

reply to_reply(const tmc_get_angle1_reply& x) {
  return make_reply(x.rc, x.hz, x.v, x.angle_accuracy, x.angle_time, x.cross_incline,
                    x.length_incline, x.incline_accuracy, x.incline_time, x.face);
}

request tmc_get_angle5_request(incline_prg mode) {
  return make_request(rpc::tmc_get_angle5, code(mode));
}

result<tmc_get_angle5_reply> parse_tmc_get_angle5(const reply& message) {
  auto v = read_params<double, double>(message);
  if (!v) return fail<tmc_get_angle5_reply>(v.error());
  return tmc_get_angle5_reply{message.rc, std::get<0>(*v), std::get<1>(*v)};
}

reply to_reply(const tmc_get_angle5_reply& x) {
  return make_reply(x.rc, x.hz, x.v);
}

request tmc_get_simple_mea_request(std::chrono::milliseconds wait, incline_prg mode) {
  return make_request(rpc::tmc_get_simple_mea, wait, code(mode));
}

result<tmc_get_simple_mea_reply> parse_tmc_get_simple_mea(const reply& message) {
  auto v = read_params<double, double, double>(message);
  if (!v) return fail<tmc_get_simple_mea_reply>(v.error());
  const auto& [hz, vz, slope] = *v;
  return tmc_get_simple_mea_reply{message.rc, hz, vz, slope};
}

reply to_reply(const tmc_get_simple_mea_reply& x) {
  return make_reply(x.rc, x.hz, x.v, x.slope_distance);
}

request tmc_do_measure_request(measure_prg command, incline_prg mode) {
  return make_request(rpc::tmc_do_measure, code(command), code(mode));
}

request tmc_get_coordinate_request(std::chrono::milliseconds wait, incline_prg mode) {
  return make_request(rpc::tmc_get_coordinate, wait, code(mode));
}

result<tmc_get_coordinate_reply> parse_tmc_get_coordinate(const reply& message) {
  auto v = read_params<double, double, double, ms, double, double, double, ms>(message);
  if (!v) return fail<tmc_get_coordinate_reply>(v.error());
  const auto& [e, n, h, t, ec, nc, hc, tc] = *v;
  return tmc_get_coordinate_reply{message.rc, e, n, h, t, ec, nc, hc, tc};
}

reply to_reply(const tmc_get_coordinate_reply& x) {
  return make_reply(x.rc, x.e, x.n, x.h, x.coord_time, x.e_cont, x.n_cont, x.h_cont,
                    x.coord_cont_time);
}

request tmc_get_full_meas_request(std::chrono::milliseconds wait, incline_prg mode) {
  return make_request(rpc::tmc_get_full_meas, wait, code(mode));
}

result<tmc_get_full_meas_reply> parse_tmc_get_full_meas(const reply& message) {
  auto v = read_params<double, double, double, double, double, double, double, ms>(message);
  if (!v) return fail<tmc_get_full_meas_reply>(v.error());
  const auto& [hz, vz, acc, cross, length, acc_incl, slope, t_dist] = *v;
  return tmc_get_full_meas_reply{message.rc, hz, vz, acc, cross, length, acc_incl, slope, t_dist};
}

reply to_reply(const tmc_get_full_meas_reply& x) {
  return make_reply(x.rc, x.hz, x.v, x.angle_accuracy, x.cross_incline, x.length_incline,
                    x.incline_accuracy, x.slope_distance, x.dist_time);
}

request tmc_quick_dist_request() {
  return make_request(rpc::tmc_quick_dist);
}

result<tmc_quick_dist_reply> parse_tmc_quick_dist(const reply& message) {
  auto v = read_params<double, double, double>(message);
  if (!v) return fail<tmc_quick_dist_reply>(v.error());
  const auto& [hz, vz, slope] = *v;
  return tmc_quick_dist_reply{message.rc, hz, vz, slope};
}

reply to_reply(const tmc_quick_dist_reply& x) {
  return make_reply(x.rc, x.hz, x.v, x.slope_distance);
}

request tmc_set_orientation_request(double hz_orientation) {
  return make_request(rpc::tmc_set_orientation, hz_orientation);
}

request tmc_set_station_request(double e0, double n0, double h0, double instrument_height) {
  return make_request(rpc::tmc_set_station, e0, n0, h0, instrument_height);
}

request tmc_get_station_request() {
  return make_request(rpc::tmc_get_station);
}

result<tmc_station> parse_tmc_get_station(const reply& message) {
  auto v = read_params<double, double, double, double>(message);
  if (!v) return fail<tmc_station>(v.error());
  const auto& [e0, n0, h0, hi] = *v;
  return tmc_station{message.rc, e0, n0, h0, hi};
}

reply to_reply(const tmc_station& x) {
  return make_reply(x.rc, x.e0, x.n0, x.h0, x.instrument_height);
}

request tmc_set_height_request(double reflector_height) {
  return make_request(rpc::tmc_set_height, reflector_height);
}

request tmc_set_edm_mode_request(edm_mode_code mode) {
  return make_request(rpc::tmc_set_edm_mode, code(mode));
}

request tmc_set_incline_switch_request(bool on) {
  return make_request(rpc::tmc_set_incline_switch, on);
}

request tmc_set_prism_corr_request(double prism_constant) {
  return make_request(rpc::tmc_set_prism_corr, prism_constant);
}

request tmc_get_prism_corr_request() {
  return make_request(rpc::tmc_get_prism_corr);
}

result<tmc_get_prism_corr_reply> parse_tmc_get_prism_corr(const reply& message) {
  auto v = read_params<double>(message);
  if (!v) return fail<tmc_get_prism_corr_reply>(v.error());
  return tmc_get_prism_corr_reply{message.rc, std::get<0>(*v)};
}

reply to_reply(const tmc_get_prism_corr_reply& x) {
  return make_reply(x.rc, x.prism_constant);
}

}  // namespace gyrorts::geocom

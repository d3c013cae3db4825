// rpc_tmc.hpp: typed TMC_* RPCs (angles, distances, coordinates, station, EDM and corrections).
#pragma once

#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/typed_reply.hpp"

#include <chrono>
#include <cstdint>

namespace gyrorts::geocom {

// TMC_INCLINE_PRG
enum class incline_prg : std::int64_t { measure = 0, automatic = 1, plane = 2 };
// TMC_MEASURE_PRG
enum class measure_prg : std::int64_t {
  stop = 0,
  def_dist = 1,
  trk_dist = 2,
  clear = 3,
  signal = 4,
  do_measure = 6,
  rtrk_dist = 8,
  red_trk_dist = 10,
  frequency = 11,
};
// EDM_MODE
enum class edm_mode_code : std::int64_t {
  not_used = 0,
  single_tape = 1,
  single_standard = 2,
  single_fast = 3,
  single_lrange = 4,
  single_srange = 5,
  cont_standard = 6,
  cont_dynamic = 7,
  cont_refless = 8,
  cont_fast = 9,
  average_ir = 10,
  average_sr = 11,
  average_lr = 12,
};

// TMC_GetAngle1 2003: %R1Q,2003:incline_prg -> rc, hz, v, angle_accuracy, angle_time,
// cross_incline, length_incline, incline_accuracy, incline_time, face (0 face I, 1 face II)
struct tmc_get_angle1_reply {
  int rc = 0;
  double hz = 0.0;
  double v = 0.0;
  double angle_accuracy = 0.0;
  std::chrono::milliseconds angle_time{0};
  double cross_incline = 0.0;
  double length_incline = 0.0;
  double incline_accuracy = 0.0;
  std::chrono::milliseconds incline_time{0};
  std::int64_t face = 0;
  friend bool operator==(const tmc_get_angle1_reply&, const tmc_get_angle1_reply&) = default;
};
request tmc_get_angle1_request(incline_prg mode);
result<tmc_get_angle1_reply> parse_tmc_get_angle1(const reply& message);
reply to_reply(const tmc_get_angle1_reply& value);

// TMC_GetAngle5 2107: %R1Q,2107:incline_prg -> rc, hz, v
struct tmc_get_angle5_reply {
  int rc = 0;
  double hz = 0.0;
  double v = 0.0;
  friend bool operator==(const tmc_get_angle5_reply&, const tmc_get_angle5_reply&) = default;
};
request tmc_get_angle5_request(incline_prg mode);
result<tmc_get_angle5_reply> parse_tmc_get_angle5(const reply& message);
reply to_reply(const tmc_get_angle5_reply& value);

// TMC_GetSimpleMea 2108: %R1Q,2108:wait_ms,incline_prg -> rc, hz, v, slope_distance
struct tmc_get_simple_mea_reply {
  int rc = 0;
  double hz = 0.0;
  double v = 0.0;
  double slope_distance = 0.0;
  friend bool operator==(const tmc_get_simple_mea_reply&,
                         const tmc_get_simple_mea_reply&) = default;
};
request tmc_get_simple_mea_request(std::chrono::milliseconds wait, incline_prg mode);
result<tmc_get_simple_mea_reply> parse_tmc_get_simple_mea(const reply& message);
reply to_reply(const tmc_get_simple_mea_reply& value);

// TMC_DoMeasure 2008: %R1Q,2008:measure_prg,incline_prg -> rc
request tmc_do_measure_request(measure_prg command, incline_prg mode);

// TMC_GetCoordinate 2082: %R1Q,2082:wait_ms,incline_prg -> rc, e, n, h, coord_time,
// e_cont, n_cont, h_cont, coord_cont_time (E, N, H order on the wire)
struct tmc_get_coordinate_reply {
  int rc = 0;
  double e = 0.0;
  double n = 0.0;
  double h = 0.0;
  std::chrono::milliseconds coord_time{0};
  double e_cont = 0.0;
  double n_cont = 0.0;
  double h_cont = 0.0;
  std::chrono::milliseconds coord_cont_time{0};
  friend bool operator==(const tmc_get_coordinate_reply&,
                         const tmc_get_coordinate_reply&) = default;
};
request tmc_get_coordinate_request(std::chrono::milliseconds wait, incline_prg mode);
result<tmc_get_coordinate_reply> parse_tmc_get_coordinate(const reply& message);
reply to_reply(const tmc_get_coordinate_reply& value);

// TMC_GetFullMeas 2167: %R1Q,2167:wait_ms,incline_prg -> rc, hz, v, angle_accuracy,
// cross_incline, length_incline, incline_accuracy, slope_distance, dist_time
// dist_time is the instrument's time (ms) of the distance measurement, the epoch of the set.
struct tmc_get_full_meas_reply {
  int rc = 0;
  double hz = 0.0;
  double v = 0.0;
  double angle_accuracy = 0.0;
  double cross_incline = 0.0;
  double length_incline = 0.0;
  double incline_accuracy = 0.0;
  double slope_distance = 0.0;
  std::chrono::milliseconds dist_time{0};
  friend bool operator==(const tmc_get_full_meas_reply&, const tmc_get_full_meas_reply&) = default;
};
request tmc_get_full_meas_request(std::chrono::milliseconds wait, incline_prg mode);
result<tmc_get_full_meas_reply> parse_tmc_get_full_meas(const reply& message);
reply to_reply(const tmc_get_full_meas_reply& value);

// TMC_QuickDist 2117: %R1Q,2117: -> rc, hz, v, slope_distance
struct tmc_quick_dist_reply {
  int rc = 0;
  double hz = 0.0;
  double v = 0.0;
  double slope_distance = 0.0;
  friend bool operator==(const tmc_quick_dist_reply&, const tmc_quick_dist_reply&) = default;
};
request tmc_quick_dist_request();
result<tmc_quick_dist_reply> parse_tmc_quick_dist(const reply& message);
reply to_reply(const tmc_quick_dist_reply& value);

// TMC_SetOrientation 2113: %R1Q,2113:hz_orientation -> rc
request tmc_set_orientation_request(double hz_orientation);

// TMC_SetStation 2010: %R1Q,2010:e0,n0,h0,instrument_height -> rc
// TMC_GetStation 2009: %R1Q,2009: -> rc, e0, n0, h0, instrument_height
struct tmc_station {
  int rc = 0;
  double e0 = 0.0;
  double n0 = 0.0;
  double h0 = 0.0;
  double instrument_height = 0.0;
  friend bool operator==(const tmc_station&, const tmc_station&) = default;
};
request tmc_set_station_request(double e0, double n0, double h0, double instrument_height);
request tmc_get_station_request();
result<tmc_station> parse_tmc_get_station(const reply& message);
reply to_reply(const tmc_station& value);

// TMC_SetHeight 2012: %R1Q,2012:reflector_height -> rc
request tmc_set_height_request(double reflector_height);

// TMC_SetEdmMode 2020: %R1Q,2020:edm_mode -> rc
request tmc_set_edm_mode_request(edm_mode_code mode);

// TMC_SetInclineSwitch 2006: %R1Q,2006:on_off -> rc
request tmc_set_incline_switch_request(bool on);

// TMC_SetPrismCorr 2024: %R1Q,2024:prism_constant_m -> rc
// TMC_GetPrismCorr 2023: %R1Q,2023: -> rc, prism_constant_m
struct tmc_get_prism_corr_reply {
  int rc = 0;
  double prism_constant = 0.0;
  friend bool operator==(const tmc_get_prism_corr_reply&,
                         const tmc_get_prism_corr_reply&) = default;
};
request tmc_set_prism_corr_request(double prism_constant);
request tmc_get_prism_corr_request();
result<tmc_get_prism_corr_reply> parse_tmc_get_prism_corr(const reply& message);
reply to_reply(const tmc_get_prism_corr_reply& value);

}  // namespace gyrorts::geocom

// engine.cpp: the engine's dispatch, its clock and busy state, control operations (advance,
// reboot, parameters), status, and the COM/CSV/BAP/MOT settings RPCs.
#include "drivers/sim/engine.hpp"

#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/typed_reply.hpp"
#include "drivers/sim/engine_detail.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace gyrorts::sim {

using namespace detail;
namespace rpc = geocom::rpc;

namespace {

// Rounds the double-valued tokens of a reply to `digits` decimals (COM_SetDoublePrecision).
void apply_precision(geocom::reply& r, std::int64_t digits) {
  if (digits >= 15) return;
  const double scale = std::pow(10.0, static_cast<double>(digits));
  for (auto& token : r.params) {
    if (token.empty() || token.front() == '"' || token.front() == '\'') continue;
    if (token.find('.') == std::string::npos) continue;
    if (auto v = geocom::decode_double(token))
      token = geocom::encode_double(std::round(*v * scale) / scale);
  }
}

}  // namespace

instrument_engine::instrument_engine(const scene& s, std::uint64_t seed)
    : instrument_engine(s, seed, std::make_shared<truth_model>(s), 0) {}

instrument_engine::instrument_engine(const scene& s, std::uint64_t seed,
                                     std::shared_ptr<truth_model> truth, std::size_t station)
    : scene_(s), truth_(std::move(truth)), station_(station), geodesy_(scene_.site), random_(seed) {
  tilt_x_ = scene_.station.tilt_x;
  tilt_y_ = scene_.station.tilt_y;
  index_orientation_ = scene_.station.orientation;
}

instrument_engine::handler instrument_engine::find_handler(std::uint32_t number) {
  static const std::array<std::pair<std::uint32_t, handler>, 48> table = {{
      {rpc::com_null_proc, &instrument_engine::on_null},
      {rpc::com_set_double_precision, &instrument_engine::on_set_double_precision},
      {rpc::com_get_double_precision, &instrument_engine::on_get_double_precision},
      {rpc::com_get_sw_version, &instrument_engine::on_get_sw_version},
      {rpc::csv_get_instrument_no, &instrument_engine::on_get_instrument_no},
      {rpc::csv_get_instrument_name, &instrument_engine::on_get_instrument_name},
      {rpc::csv_get_int_temp, &instrument_engine::on_get_int_temp},
      {rpc::csv_check_power, &instrument_engine::on_check_power},
      {rpc::csv_get_sw_version, &instrument_engine::on_get_firmware},
      {rpc::csv_get_device_config, &instrument_engine::on_get_device_config},
      {rpc::tmc_get_angle1, &instrument_engine::on_get_angle1},
      {rpc::tmc_get_angle5, &instrument_engine::on_get_angle5},
      {rpc::tmc_get_simple_mea, &instrument_engine::on_get_simple_mea},
      {rpc::tmc_get_full_meas, &instrument_engine::on_get_full_meas},
      {rpc::tmc_quick_dist, &instrument_engine::on_quick_dist},
      {rpc::tmc_get_coordinate, &instrument_engine::on_get_coordinate},
      {rpc::tmc_do_measure, &instrument_engine::on_do_measure},
      {rpc::tmc_set_orientation, &instrument_engine::on_set_orientation},
      {rpc::tmc_set_station, &instrument_engine::on_set_station},
      {rpc::tmc_get_station, &instrument_engine::on_get_station},
      {rpc::tmc_set_height, &instrument_engine::on_set_height},
      {rpc::tmc_set_edm_mode, &instrument_engine::on_set_edm_mode},
      {rpc::tmc_set_incline_switch, &instrument_engine::on_set_incline_switch},
      {rpc::tmc_set_prism_corr, &instrument_engine::on_set_prism_corr},
      {rpc::tmc_get_prism_corr, &instrument_engine::on_get_prism_corr},
      {rpc::bap_set_target_type, &instrument_engine::on_set_target_type},
      {rpc::bap_set_prism_type, &instrument_engine::on_set_prism_type},
      {rpc::bap_set_meas_prg, &instrument_engine::on_set_meas_prg},
      {rpc::aut_make_positioning, &instrument_engine::on_make_positioning},
      {rpc::aut_change_face, &instrument_engine::on_change_face},
      {rpc::aut_fine_adjust, &instrument_engine::on_fine_adjust},
      {rpc::aut_search, &instrument_engine::on_search},
      {rpc::aut_lock_in, &instrument_engine::on_lock_in},
      {rpc::aus_set_user_atr_state, &instrument_engine::on_set_user_atr_state},
      {rpc::aus_set_user_lock_state, &instrument_engine::on_set_user_lock_state},
      {rpc::aus_get_user_lock_state, &instrument_engine::on_get_user_lock_state},
      {rpc::aut_set_search_area, &instrument_engine::on_set_search_area},
      {rpc::aut_ps_enable_range, &instrument_engine::on_ps_enable_range},
      {rpc::aut_ps_set_range, &instrument_engine::on_ps_set_range},
      {rpc::aut_ps_search_window, &instrument_engine::on_ps_search_window},
      {rpc::aut_ps_search_next, &instrument_engine::on_ps_search_next},
      {rpc::mot_start_controller, &instrument_engine::on_start_controller},
      {rpc::mot_stop_controller, &instrument_engine::on_stop_controller},
      {rpc::mot_read_lock_status, &instrument_engine::on_read_lock_status},
      {rpc::gyr_start_north_seek, &instrument_engine::on_start_north_seek},
      {rpc::gyr_get_north_seek_result, &instrument_engine::on_get_north_seek_result},
      {rpc::lev_get_status, &instrument_engine::on_lev_get_status},
      {rpc::lev_start_levelling, &instrument_engine::on_lev_start},
  }};
  for (const auto& [n, h] : table) {
    if (n == number) return h;
  }
  return nullptr;
}

engine_output instrument_engine::handle(const geocom::request& request, sim_time now) {
  advance_to(now);
  engine_output out;
  if (busy(now)) {
    out = reply_rc(rc_tmc_busy, now);
  } else if (!profile_has(scene_.identity.profile, request.rpc) ||
             (!scene_.identity.lock && is_lock_rpc(request.rpc))) {
    out = reply_rc(rc_proc_unavail, now);
  } else if (const auto h = find_handler(request.rpc)) {
    out = (this->*h)(request, now);
  } else {
    out = reply_rc(rc_proc_unavail, now);
  }
  out.reply.trid = request.trid;
  apply_precision(out.reply, settings_.double_precision);
  return out;
}

engine_output instrument_engine::undecodable(sim_time now) const {
  return reply_rc(rc_cant_decode, now);
}

engine_output instrument_engine::reply_with(geocom::reply r, sim_time at) const {
  engine_output out;
  out.reply = std::move(r);
  out.send_at = at + from_seconds(scene_.rts.latency);
  return out;
}

engine_output instrument_engine::reply_rc(int rc, sim_time at) const {
  return reply_with(geocom::make_reply(rc), at);
}

std::int64_t instrument_engine::instrument_ms(sim_time t) const {
  return std::chrono::duration_cast<std::chrono::milliseconds>(t - boot_at_).count();
}

bool instrument_engine::motors_busy(sim_time now) const {
  return (levelling_.state == op_state::running && now < levelling_.end) ||
         (gyro_.state == op_state::running && now < gyro_.end);
}

void instrument_engine::advance_to(sim_time now) {
  if (levelling_.state == op_state::running && now >= levelling_.end) {
    const double range = scene_.levelling.range;
    if (std::hypot(tilt_x_, tilt_y_) <= range) {
      tilt_x_ = levelling_.tilt_x;
      tilt_y_ = levelling_.tilt_y;
      levelling_.state = op_state::done;
    } else {
      levelling_.state = op_state::failed;
    }
  }
  if (gyro_.state == op_state::running && now >= gyro_.end) gyro_.state = op_state::done;
  update_lock(now);
}

void instrument_engine::advance(sim_time now, std::optional<double> distance) {
  advance_to(now);
  lose_lock(now);
  const auto& a = truth_->advance_params_now(station_);
  const double rotation = random_.normal(a.rotation_sigma);
  const double tx = random_.normal(a.tilt_sigma);
  const double ty = random_.normal(a.tilt_sigma);
  truth_->advance(station_, now, distance.value_or(a.distance), a.height_change, rotation);
  index_orientation_ = geo::normalize_2pi(index_orientation_ + rotation);
  tilt_x_ = tx;
  tilt_y_ = ty;
  if (levelling_.state != op_state::running) levelling_.state = op_state::idle;
  if (gyro_.state == op_state::running) gyro_.state = op_state::failed;
}

void instrument_engine::shift(sim_time now, double dn, double de, double dh) {
  advance_to(now);
  truth_->shift(station_, now, dn, de, dh);
}

void instrument_engine::reboot(sim_time now, double busy_seconds) {
  advance_to(now);
  lose_lock(now);
  busy_until_ = now + from_seconds(busy_seconds / scene_.time_scale);
  boot_at_ = busy_until_;
  reset_settings(now);
}

void instrument_engine::reset_settings(sim_time now) {
  settings_ = settings{};
  tracking_ = false;
  distance_.reset();
  last_distance_epoch_.reset();
  gyro_ = gyro_run{};
  if (levelling_.state == op_state::running) levelling_.state = op_state::failed;
  levelling_.state = op_state::idle;
  truth_->set_orientation(station_, now, index_orientation_);
}

void instrument_engine::apply_params(sim_time now, const scene& updated) {
  advance_to(now);
  scene_.time_scale = updated.time_scale;
  scene_.identity = updated.identity;
  scene_.gyro = updated.gyro;
  scene_.levelling = updated.levelling;
  scene_.rts = updated.rts;
  scene_.atr = updated.atr;
  scene_.power_search = updated.power_search;
  scene_.occlusions = updated.occlusions;
  truth_->set_occlusions(updated.occlusions);
}

nlohmann::json instrument_engine::status(sim_time now) {
  advance_to(now);
  static constexpr std::array<const char*, 4> states = {"idle", "running", "done", "failed"};
  static constexpr std::array<const char*, 4> lev = {"idle", "levelling", "level", "failed"};
  static constexpr std::array<const char*, 3> locks = {"locked_out", "locked_in", "prediction"};
  const auto inc = current_incline();
  nlohmann::json out = {
      {"instrument_ms", instrument_ms(now)},
      {"busy", busy(now)},
      {"levelling", lev[static_cast<std::size_t>(levelling_.state)]},
      {"north_seek", states[static_cast<std::size_t>(gyro_.state)]},
      {"lock", locks[static_cast<std::size_t>(lock_status(now))]},
      {"locked_prism", lock_.locked ? nlohmann::json(truth_->prisms()[lock_.prism].params.id)
                                    : nlohmann::json(nullptr)},
      {"pointing", {{"hz", pointing_.hz}, {"v", pointing_.v}}},
      {"incline", {{"cross", inc.cross}, {"length", inc.length}}},
      {"tracking", tracking_},
      {"atr", settings_.atr_user},
      {"lock_enabled", settings_.lock_user},
      {"rng_draws", random_.draws()},
  };
  return out;
}

// --- COM / CSV ------------------------------------------------------------------------------

engine_output instrument_engine::on_null(const geocom::request&, sim_time now) {
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_set_double_precision(const geocom::request& r, sim_time now) {
  const auto digits = args(r).integer(0);
  if (!digits || *digits < 0 || *digits > 15) return reply_rc(rc_ivparam, now);
  settings_.double_precision = *digits;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_get_double_precision(const geocom::request&, sim_time now) {
  return reply_with(geocom::make_reply(rc_ok, settings_.double_precision), now);
}

engine_output instrument_engine::on_get_sw_version(const geocom::request&, sim_time now) {
  const auto& id = scene_.identity;
  return reply_with(geocom::make_reply(rc_ok, id.release, id.version, id.subversion), now);
}

engine_output instrument_engine::on_get_instrument_no(const geocom::request&, sim_time now) {
  return reply_with(geocom::make_reply(rc_ok, scene_.identity.serial), now);
}

engine_output instrument_engine::on_get_instrument_name(const geocom::request&, sim_time now) {
  return reply_with(geocom::make_reply(rc_ok, scene_.identity.name), now);
}

engine_output instrument_engine::on_get_int_temp(const geocom::request&, sim_time now) {
  return reply_with(geocom::make_reply(rc_ok, scene_.identity.internal_temperature), now);
}

engine_output instrument_engine::on_get_firmware(const geocom::request&, sim_time now) {
  const auto& id = scene_.identity;
  return reply_with(
      geocom::make_reply(rc_ok, id.firmware_release, id.firmware_version, id.firmware_subversion),
      now);
}

engine_output instrument_engine::on_get_device_config(const geocom::request&, sim_time now) {
  const auto& id = scene_.identity;
  return reply_with(geocom::make_reply(rc_ok, id.device_class, id.device_options), now);
}

engine_output instrument_engine::on_check_power(const geocom::request&, sim_time now) {
  const std::int64_t external = 1;
  return reply_with(geocom::make_reply(rc_ok, scene_.identity.battery_percent, external, external),
                    now);
}

// --- BAP / MOT ------------------------------------------------------------------------------

engine_output instrument_engine::on_set_target_type(const geocom::request& r, sim_time now) {
  const auto v = args(r).integer(0);
  if (!v || *v < 0 || *v > 1) return reply_rc(rc_ivparam, now);
  settings_.target_type = *v;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_set_prism_type(const geocom::request& r, sim_time now) {
  const auto v = args(r).integer(0);
  if (!v || *v < 0 || *v > 12) return reply_rc(rc_ivparam, now);
  // Leica's constants relative to its round prism, metres; -1: keep the current value (user
  // types, and those whose constant the simulator does not know).
  static constexpr std::array<double, 13> constants = {
      0.0, 0.0175, 0.0344, 0.0231, -1.0, -1.0, -1.0, 0.030, 0.0, -1.0, -1.0, -1.0, -1.0};
  settings_.prism_type = *v;
  const double c = constants[static_cast<std::size_t>(*v)];
  if (c != -1.0) settings_.prism_corr = c;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_set_meas_prg(const geocom::request& r, sim_time now) {
  const auto v = args(r).integer(0);
  if (!v || *v < 0 || *v > 11) return reply_rc(rc_ivparam, now);
  settings_.meas_prg = *v;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_start_controller(const geocom::request& r, sim_time now) {
  const auto v = args(r).integer(0);
  if (!v) return reply_rc(rc_ivparam, now);
  if (motors_busy(now)) return reply_rc(rc_mot_busy, now);
  settings_.controller_mode = *v;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_stop_controller(const geocom::request& r, sim_time now) {
  if (!args(r).integer(0)) return reply_rc(rc_ivparam, now);
  settings_.controller_mode = 0;
  return reply_rc(rc_ok, now);
}

engine_output instrument_engine::on_read_lock_status(const geocom::request&, sim_time now) {
  return reply_with(geocom::make_reply(rc_ok, lock_status(now)), now);
}

}  // namespace gyrorts::sim

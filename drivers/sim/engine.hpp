// engine.hpp: the simulated gyro RTS, sans I/O: one GeoCOM request in, one reply out (with the
// instant it may be sent), evaluated against the truth at explicit times. Deterministic: the same
// scene, seed and requests give the same replies.
#pragma once

#include "drivers/geocom/codec.hpp"
#include "drivers/sim/physics.hpp"
#include "drivers/sim/rng.hpp"
#include "drivers/sim/scene.hpp"
#include "drivers/sim/sim_clock.hpp"
#include "drivers/sim/truth.hpp"
#include "geo/angles.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::sim {

// One observation the instrument served (a line of the truth log).
struct served_observation {
  std::uint32_t rpc = 0;
  int rc = 0;
  std::optional<std::size_t> prism;  // the prism measured, if any
  sim_time angle_epoch{0};
  std::optional<sim_time> distance_epoch;
  std::int64_t instrument_ms = 0;
  double hz = 0.0, v = 0.0;
  std::optional<double> slope;
};

// One north seek's result with what the gyro should have said (a line of the truth log).
struct served_north_seek {
  sim_time epoch{0};
  double hz = 0.0;
  double gyro_azimuth = 0.0;
  double true_gyro_azimuth = 0.0;  // without the run's random error
  double convergence = 0.0;
  double true_constant = 0.0;
  double orientation = 0.0;
};

struct engine_output {
  geocom::reply reply;
  sim_time send_at{0};  // the reply may not leave before this (latency, motion, rate limit)
  std::optional<served_observation> observation;
  std::optional<served_north_seek> north_seek;
};

class instrument_engine {
 public:
  // An instrument alone in its truth: the first station of `s`.
  instrument_engine(const scene& s, std::uint64_t seed);
  // Station `station` of a truth shared with other instruments; `s` is the scene as that station
  // sees it (station_view).
  instrument_engine(const scene& s, std::uint64_t seed, std::shared_ptr<truth_model> truth,
                    std::size_t station);

  engine_output handle(const geocom::request& request, sim_time now);
  // The reply to a line that did not decode (3080).
  engine_output undecodable(sim_time now) const;

  // Control operations (the HTTP endpoint).
  void advance(sim_time now, std::optional<double> distance);
  void reboot(sim_time now, double busy_seconds);
  // The station moves by (dn, de, dh) m without a tilt change or a lock loss: nothing on the
  // instrument shows it (a support that slipped).
  void shift(sim_time now, double dn, double de, double dh);
  // Replaces the run-time sections of the scene (validated by the caller).
  void apply_params(sim_time now, const scene& updated);

  const scene& current_scene() const { return scene_; }
  const truth_model& truth() const { return *truth_; }
  // Which station of the truth this instrument stands on, and that station at t.
  std::size_t station_index() const { return station_; }
  const std::string& station_id() const { return scene_.station.id; }
  const station_epoch& station_truth(sim_time t) const { return truth_->station_at(station_, t); }
  const site_geodesy& geodesy() const { return geodesy_; }
  std::int64_t instrument_ms(sim_time t) const;
  nlohmann::json status(sim_time now);

 private:
  struct pointing {
    double hz = 0.0;
    double v = geo::pi / 2.0;
  };
  struct direction {
    double hz = 0.0, v = 0.0, slope = 0.0;
  };
  enum class op_state : std::int64_t { idle = 0, running = 1, done = 2, failed = 3 };
  struct gyro_run {
    op_state state = op_state::idle;
    sim_time start{0}, end{0};
    double hz = 0.0, gyro_azimuth = 0.0;
    served_north_seek record;
    bool logged = false;
  };
  struct levelling_run {
    op_state state = op_state::idle;
    sim_time start{0}, end{0};
    double tilt_x = 0.0, tilt_y = 0.0;  // the tilt once it finishes
  };
  struct lock_track {
    bool locked = false;
    std::size_t prism = 0;
    sim_time checked{0};
    std::optional<sim_time> lost_at;
  };
  struct stored_distance {
    std::optional<double> slope;  // empty: measured, but no prism in the beam
    std::optional<std::size_t> prism;
    sim_time epoch{0};
  };
  struct settings {
    double e0 = 0.0, n0 = 0.0, h0 = 0.0, hi = 0.0;
    double reflector_height = 0.0;
    double prism_corr = 0.0;
    std::int64_t edm_mode = 2, target_type = 0, prism_type = 0, meas_prg = 0;
    std::int64_t controller_mode = 0;
    bool incline_switch = true;
    bool atr_user = false;
    bool lock_user = false;
    double area_hz = 0.0, area_v = geo::pi / 2.0, area_range_hz = geo::two_pi;
    double area_range_v = geo::pi;
    bool area_enabled = false;
    bool ps_range_enabled = false;
    double ps_min = 0.0, ps_max = 1e9;
    std::int64_t double_precision = 15;
  };

  using handler = engine_output (instrument_engine::*)(const geocom::request&, sim_time);
  static handler find_handler(std::uint32_t rpc);

  // Bring every running process up to `now`: finished levelling and gyro runs, the lock.
  void advance_to(sim_time now);
  bool busy(sim_time now) const { return now < busy_until_; }
  bool motors_busy(sim_time now) const;
  engine_output reply_rc(int rc, sim_time at) const;
  engine_output reply_with(geocom::reply r, sim_time at) const;

  // Geometry.
  direction direction_to(std::size_t prism, sim_time t) const;
  bool visible(std::size_t prism, sim_time t) const;
  bool in_window(const direction& d, const pointing& centre, double hz_half, double v_half) const;
  std::optional<std::size_t> nearest_in_window(sim_time t, const pointing& centre, double hz_half,
                                               double v_half) const;
  std::vector<std::size_t> all_in_window(sim_time t, const pointing& centre, double hz_half,
                                         double v_half) const;
  void point_at(std::size_t prism, sim_time t);
  bool face_two() const { return pointing_.v > geo::pi; }
  double motion_time(const pointing& from, const pointing& to) const;
  incline current_incline() const;
  bool compensated() const;

  // Lock.
  void update_lock(sim_time now);
  void lose_lock(sim_time at);
  std::int64_t lock_status(sim_time now) const;
  // ATR acquisition of the nearest prism around the pointing; rc 0 (with the prism), 8710, 8711.
  struct acquisition {
    int rc = 0;
    std::optional<std::size_t> prism;
  };
  acquisition acquire(sim_time start, sim_time end, double hz_half, double v_half);
  // Turn the telescope (losing the lock), then with atr == 1 fine-adjust onto a prism.
  engine_output position(sim_time now, pointing target, std::int64_t atr);

  // Measurement.
  struct measured {
    double hz = 0.0, v = 0.0;
    std::optional<double> slope;
    std::optional<std::size_t> prism;
    sim_time angle_epoch{0};
    std::optional<sim_time> distance_epoch;
    incline inc;
    int rc = 0;
  };
  std::optional<std::size_t> prism_in_view(sim_time t) const;
  void measure_angles(sim_time t, measured& m);
  stored_distance measure_distance(sim_time t);
  measured take_measurement(sim_time now, bool with_distance, sim_time& send_at);
  sim_time rate_limited(sim_time now);
  served_observation record(std::uint32_t rpc, const measured& m) const;

  // Handlers (one per RPC).
  engine_output on_null(const geocom::request&, sim_time);
  engine_output on_set_double_precision(const geocom::request&, sim_time);
  engine_output on_get_double_precision(const geocom::request&, sim_time);
  engine_output on_get_sw_version(const geocom::request&, sim_time);
  engine_output on_get_instrument_no(const geocom::request&, sim_time);
  engine_output on_get_instrument_name(const geocom::request&, sim_time);
  engine_output on_get_int_temp(const geocom::request&, sim_time);
  engine_output on_check_power(const geocom::request&, sim_time);
  engine_output on_get_firmware(const geocom::request&, sim_time);
  engine_output on_get_device_config(const geocom::request&, sim_time);
  engine_output on_get_angle1(const geocom::request&, sim_time);
  engine_output on_get_angle5(const geocom::request&, sim_time);
  engine_output on_get_simple_mea(const geocom::request&, sim_time);
  engine_output on_get_full_meas(const geocom::request&, sim_time);
  engine_output on_quick_dist(const geocom::request&, sim_time);
  engine_output on_get_coordinate(const geocom::request&, sim_time);
  engine_output on_do_measure(const geocom::request&, sim_time);
  engine_output on_set_orientation(const geocom::request&, sim_time);
  engine_output on_set_station(const geocom::request&, sim_time);
  engine_output on_get_station(const geocom::request&, sim_time);
  engine_output on_set_height(const geocom::request&, sim_time);
  engine_output on_set_edm_mode(const geocom::request&, sim_time);
  engine_output on_set_incline_switch(const geocom::request&, sim_time);
  engine_output on_set_prism_corr(const geocom::request&, sim_time);
  engine_output on_get_prism_corr(const geocom::request&, sim_time);
  engine_output on_set_target_type(const geocom::request&, sim_time);
  engine_output on_set_prism_type(const geocom::request&, sim_time);
  engine_output on_set_meas_prg(const geocom::request&, sim_time);
  engine_output on_make_positioning(const geocom::request&, sim_time);
  engine_output on_change_face(const geocom::request&, sim_time);
  engine_output on_fine_adjust(const geocom::request&, sim_time);
  engine_output on_search(const geocom::request&, sim_time);
  engine_output on_lock_in(const geocom::request&, sim_time);
  engine_output on_set_user_atr_state(const geocom::request&, sim_time);
  engine_output on_set_user_lock_state(const geocom::request&, sim_time);
  engine_output on_get_user_lock_state(const geocom::request&, sim_time);
  engine_output on_set_search_area(const geocom::request&, sim_time);
  engine_output on_ps_enable_range(const geocom::request&, sim_time);
  engine_output on_ps_set_range(const geocom::request&, sim_time);
  engine_output on_ps_search_window(const geocom::request&, sim_time);
  engine_output on_ps_search_next(const geocom::request&, sim_time);
  engine_output on_start_controller(const geocom::request&, sim_time);
  engine_output on_stop_controller(const geocom::request&, sim_time);
  engine_output on_read_lock_status(const geocom::request&, sim_time);
  engine_output on_start_north_seek(const geocom::request&, sim_time);
  engine_output on_get_north_seek_result(const geocom::request&, sim_time);
  engine_output on_lev_get_status(const geocom::request&, sim_time);
  engine_output on_lev_start(const geocom::request&, sim_time);

  // PowerSearch: the first prism found sweeping from `from_hz` in `direction` (+1 clockwise)
  // over `extent` radians, beyond `skip`, within v_half of centre_v.
  struct sweep {
    double from_hz = 0.0;
    int direction = 1;
    double extent = 0.0;
    double skip = -1.0;
    double centre_v = 0.0;
    double v_half = 0.0;
  };
  sweep window_sweep() const;
  int power_search(sim_time now, const sweep& s, sim_time& send_at);
  void reset_settings(sim_time now);

  scene scene_;
  std::shared_ptr<truth_model> truth_;
  std::size_t station_ = 0;
  site_geodesy geodesy_;
  rng random_;
  settings settings_;
  pointing pointing_;
  lock_track lock_;
  gyro_run gyro_;
  levelling_run levelling_;
  double tilt_x_ = 0.0, tilt_y_ = 0.0;
  double index_orientation_ = 0.0;  // omega of the circle's index (what a reboot returns to)
  bool tracking_ = false;
  std::optional<stored_distance> distance_;
  std::optional<sim_time> last_distance_epoch_;
  sim_time boot_at_{0};
  sim_time busy_until_{0};
};

}  // namespace gyrorts::sim

// station.hpp: one gyro RTS station: its state machine, its jobs on a strand, and automatic mode.
#pragma once

#include "drivers/instrument.hpp"
#include "geo/crs.hpp"
#include "geo/error_model.hpp"
#include "geo/free_station.hpp"
#include "geo/kalman.hpp"
#include "geo/polar.hpp"
#include "service/config/config.hpp"
#include "service/errors.hpp"
#include "service/fix.hpp"
#include "service/records/gyro_calibration.hpp"
#include "service/setup_record.hpp"
#include "service/station/face.hpp"
#include "service/station/state_machine.hpp"
#include "service/station/validation.hpp"
#include "service/station_event.hpp"

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/awaitable.hpp>
#include <boost/asio/cancellation_signal.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>

#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::service {

// Where a station's results go. Called on the station's strand; must not block.
struct station_sinks {
  std::function<void(const fix&)> on_fix;
  std::function<void(const station_event&)> on_event;
  std::function<void(const setup_record&)> on_setup;
  // Gyro calibrations (empty: none can be run): stores a finished one and answers with its id
  // (the store's blocking work runs elsewhere; the awaitable resumes on the caller's executor).
  std::function<boost::asio::awaitable<result<records::gyro_calibration_record>>(
      records::gyro_calibration_record)>
      store_calibration;
  // The latest accepted calibration of the instrument with this serial number, if any.
  std::function<std::optional<records::accepted_gyro_constant>(const std::string& serial)>
      accepted_constant;
};

// A gyro calibration while it runs (GET /stations/{id}).
struct calibration_progress {
  int runs = 0;  // asked for
  int done = 0;  // north seeks finished
  std::string by;
  clock::time_point started;
};

// The control points and targets, replaced as a whole when the API changes them.
struct catalogue {
  std::vector<control_point_config> control_points;
  std::vector<target_config> targets;
  // The configuration's corridor of each target whose corridor a PUT changed.
  std::map<std::string, target_region> configured;
  // The stored versions of the two lists (site_list_versions); 0: not known (no database).
  std::int64_t control_points_version = 0;
  std::int64_t targets_version = 0;
  const control_point_config* control_point(std::string_view id) const;
  const target_config* target(std::string_view id) const;
  // The configuration's corridor of `t` (its own unless a PUT changed it).
  const target_region& configured_region(const target_config& t) const;
};

// Reductions and convergence at the site, computed once from the configuration.
struct site_model {
  geo::crs grid;
  geo::reduction_params reduction;  // grid_scale at the station's approximate position
  double convergence = 0.0;         // rad, at the station
  double geoid_separation = 0.0;    // m, site.geoid_separation
  static site_model make(const site_config& site, const station_config& station);
  // A grid point as latitude and longitude (PROJ's inverse of the grid) and ellipsoidal height
  // (grid height + geoid_separation); NaN where the grid has no inverse.
  geodetic_position geodetic_of(const geo::grid_point& p) const;
};

struct station_view_data {
  station_state state = station_state::disconnected;
  bool automatic = false;
  std::string target;
  std::optional<setup_record> setup;
  std::optional<fix> last_fix;
  std::optional<drivers::identity> instrument;
  // The optional functions in use (the config's choice, or what the instrument answered at
  // connect); empty before the first connect.
  std::optional<drivers::capabilities> capabilities;
  // What the station waits for that only a person can give (empty when nothing), e.g. a target
  // to search when its configuration lists none.
  std::string attention;
  std::optional<calibration_progress> calibration;  // while calibrating_gyro
};

// One target's corridor as a station sees it: the reference, where it was anchored, and now.
struct corridor_view {
  std::string target;
  bool anchored = false;  // false: not yet set up since the corridor was given (offset 0)
  corridor_anchor anchor;
  target_region current;
  double offset_northing = 0.0, offset_easting = 0.0;
};

class station : public std::enable_shared_from_this<station> {
 public:
  using strand_type = boost::asio::strand<boost::asio::any_io_executor>;
  // The instrument must run on `strand` too (its I/O is driven from the station's jobs).
  station(strand_type strand, station_config config, site_model site,
          std::shared_ptr<const catalogue> items, std::unique_ptr<drivers::instrument> instrument,
          station_sinks sinks, std::int64_t next_seq, std::int64_t next_setup_id,
          std::optional<setup_record> restored = std::nullopt);

  const std::string& id() const { return config_.id; }
  // The targets the configuration lists for this station (fixed at construction).
  const std::vector<std::string>& config_targets() const { return config_targets_; }
  void start();
  // Cancels every job (their instrument operations and waits end at once), closes the instrument
  // and returns when the last job has finished; the station can not be restarted.
  boost::asio::awaitable<void> shutdown();

  // An instruction from the API (role "operator") or anything else that speaks for a person.
  // Runs on the station's strand; answers with the state after it.
  boost::asio::awaitable<result<std::string>> command(std::string name,
                                                      std::optional<std::string> target,
                                                      std::string role, std::string actor);

  // Starts a gyro calibration of `runs` north seeks on the current set-up (docs/method.md);
  // answers with the state after it. errc::invalid_in_state (the state, no gyro, a set-up not
  // from two control points or more), errc::invalid_value (runs), errc::db_unavailable.
  boost::asio::awaitable<result<std::string>> start_gyro_calibration(int runs, std::string role,
                                                                     std::string actor);

  // `reanchor`: the targets' corridors were given again (a PUT): each is anchored at the current
  // set-up (at the next one when there is none).
  void replace_catalogue(std::shared_ptr<const catalogue> items, bool reanchor = false);
  station_view_data view() const;
  // The target as this station sees it now: a corridor that follows the station moved by the
  // station's displacement since its anchor (station_face.cpp).
  target_config placed(const target_config& target) const;
  // Every target's corridor as this station sees it.
  std::vector<corridor_view> corridors() const;

 private:
  using awaitable = boost::asio::awaitable<void>;

  // Core (station.cpp).
  result<station_state> apply_instruction(station_event_kind event,
                                          const std::optional<std::string>& target,
                                          const std::string& role, const std::string& actor);
  void respond(std::uint64_t generation, station_event_kind event, std::string reason);
  void enter(station_state next, std::string reason);
  void on_entered();
  void decide();
  void publish_fault(std::string reason);
  void forget_setup();
  bool current(std::uint64_t generation) const { return generation == generation_ && running_; }
  void spawn(awaitable job);
  std::shared_ptr<const catalogue> items() const;
  std::string current_target_id() const;
  void update_view();
  // Set up in automatic mode with no target to search: only a person can move the station on.
  bool waits_without_target() const;
  bool is_link_error(const boost::system::error_code& ec) const;
  void fail_job(std::uint64_t generation, const boost::system::error_code& ec,
                station_event_kind on_other, std::string what);

  awaitable link_watch_job(std::uint64_t generation);

  // Set-up jobs (station_setup_jobs.cpp).
  awaitable connect_job(std::uint64_t generation);
  awaitable level_job(std::uint64_t generation);
  awaitable compensator_job(std::uint64_t generation);
  awaitable orient_job(std::uint64_t generation);
  awaitable search_control_point_job(std::uint64_t generation);
  awaitable register_job(std::uint64_t generation);
  geo::sigma_model sigma_for(const control_point_config* cp) const;
  // Without an orientation: which control point not yet registered a sight fits best by its
  // distance and zenith angle (null when none fits), with the verdict.
  std::pair<const control_point_config*, verdict> identify_control_point(
      const catalogue& cat, const geo::polar_observation& sight) const;
  // Makes `id` the next control point to observe (the order of the rest is kept otherwise).
  void take_next(const std::string& id);
  void finish_setup(const geo::station_setup& setup, std::string method, std::string residuals,
                    double sigma0, std::string quality);
  // The face at a new set-up (station_face.cpp): the advance since the last set-up, the anchors of
  // corridors not yet anchored; the set-up record's face_json.
  std::string face_at_setup(const setup_record& record);
  void restore(const setup_record& last);

  // Gyro calibration (station_calibration.cpp).
  awaitable calibrate_job(std::uint64_t generation);
  result<records::calibration_station> calibration_station_now() const;
  void resume_after_calibration();
  // The gyro constant set-ups use now (rad) and the calibration it comes from (0: the config's).
  std::pair<double, std::int64_t> gyro_constant_in_use() const;

  // Measuring jobs (station_tracking.cpp).
  awaitable search_target_job(std::uint64_t generation);
  awaitable track_job(std::uint64_t generation);
  awaitable wait_for(std::chrono::steady_clock::duration d);
  boost::asio::awaitable<drivers::result<drivers::measurement>> search_and_measure(
      double hz, double v, double window,
      std::optional<std::pair<double, double>> range = std::nullopt);
  bool instrument_restarted(std::uint64_t generation);
  void publish_fix(const drivers::measurement& m, const target_config& target,
                   const geo::polar_fix& pf);

  strand_type strand_;
  station_config config_;
  const std::vector<std::string> config_targets_ = config_.targets;
  site_model site_;
  std::unique_ptr<drivers::instrument> instrument_;
  station_sinks sinks_;

  // Owned by the strand.
  station_state state_ = station_state::disconnected;
  std::uint64_t generation_ = 0;
  bool running_ = true;
  bool automatic_ = true;
  int control_point_failures_ = 0;
  int target_failures_ = 0;
  int setup_failures_ = 0;
  bool register_now_ = false;
  bool said_no_target_ = false;  // the "no target to search" note was given
  std::int64_t setup_id_ = 0;
  bool reacquiring_ = false;
  std::size_t target_index_ = 0;
  std::optional<std::string> requested_target_;
  std::optional<double> omega_gyro_;
  drivers::capabilities caps_;  // in use: set at every connect
  // How the current set-up orients (service/station/orientation_choice.hpp): by the gyro's north
  // seek, or without it from the control points alone; and what the next choice depends on.
  bool orient_by_gyro_ = false;
  bool gyro_fallback_ = false;   // the control points did not suffice: orient again by the gyro
  int setups_without_gyro_ = 0;  // set-ups without the gyro since the last north seek
  std::optional<std::chrono::steady_clock::time_point> last_north_seek_;  // since the start
  // Without a gyro: the orientation the first control point of this set-up gives (with the
  // uncertainty of the approximate position behind it), and the last set-up's, where to look first.
  std::optional<double> omega_estimate_;
  double omega_estimate_uncertainty_ = 0.0;
  std::optional<double> omega_prior_;
  std::optional<double> sweep_from_;  // where the next horizon sweep starts (a wrong prism before)
  std::optional<drivers::level_status> level_;
  std::size_t next_control_point_ = 0;
  std::vector<geo::control_sight> sights_;
  std::optional<geo::polar_observation> found_sight_;
  std::optional<verdict> found_verdict_;
  std::optional<geo::station_setup> setup_;
  std::shared_ptr<const geo::station_setup> published_setup_;  // setup_, as its fixes carry it
  std::map<std::string, geo::cv_kalman> filters_;
  std::int64_t next_seq_;
  std::int64_t next_setup_id_;
  std::chrono::steady_clock::time_point tracking_since_;
  // One cancellation signal per running job (shutdown emits them all), and the timer shutdown
  // waits on: the last job to end cancels it.
  std::list<boost::asio::cancellation_signal> jobs_;
  boost::asio::steady_timer jobs_done_;
  std::uint64_t instrument_restarts_ = 0;  // instrument_->restarts() when last connected

  bool moved_since_setup_ = false;  // a support move came after the last set-up

  mutable std::mutex face_mutex_;           // guards the two below, read from any thread
  std::optional<setup_record> last_setup_;  // the latest set-up (taken back at start)
  std::map<std::string, corridor_anchor> anchors_;

  // Gyro calibration: the run asked for, where, and the target to search again afterwards; the
  // instrument's serial (from its identity) and the constant the current set-up used.
  int calibration_runs_ = 0;
  std::string calibration_by_;
  records::calibration_station calibration_at_;
  std::optional<std::string> resume_target_;
  bool calibration_open_ = false;  // running and not stored: leaving the state abandons it
  int calibration_done_ = 0;       // north seeks finished
  std::string serial_;
  std::string instrument_name_;
  double gyro_constant_used_ = 0.0;
  std::int64_t gyro_calibration_used_ = 0;
  // Where site_.convergence was computed: the configured approximate position.
  std::pair<double, double> convergence_point_{config_.approx_northing, config_.approx_easting};

  mutable std::mutex view_mutex_;  // guards the two below, read from any thread
  station_view_data view_;
  std::shared_ptr<const catalogue> items_;
};

}  // namespace gyrorts::service

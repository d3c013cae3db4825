// instrument.hpp: the interface the service drives every gyro RTS through (GeoCOM or otherwise).
#pragma once

#include "drivers/instrument_error.hpp"

#include <boost/asio/awaitable.hpp>
#include <boost/system/error_code.hpp>
#include <boost/system/result.hpp>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace gyrorts::drivers {

// Failure contract: expected domain failures (no target, timeout, link down, bad reply) are values
// carried in the error_code of a result; only programming errors and resource exhaustion throw.
// Callers compare the codes with drivers::instrument_condition (instrument_error.hpp), never with a
// protocol's own numbers.
template <class T>
using result = boost::system::result<T, boost::system::error_code>;

using clock = std::chrono::system_clock;

// How serious the instrument's return code was for a reply that still carried data.
enum class severity : std::uint8_t { ok, warning, error };
const char* to_string(severity value);

struct identity {
  std::string name;        // CSV_GetInstrumentName
  std::string serial;      // CSV_GetInstrumentNo
  std::string sw_version;  // COM_GetSWVersion: the GeoCOM interface's "release.version.subversion"
  // CSV_GetSWVersion: the instrument's firmware, "release.version.subversion"; empty when the
  // instrument does not answer it.
  std::string firmware;
  // CSV_GetDeviceConfig: the accuracy class and the bit set of fitted options (TPS_DEVICE_TYPE),
  // when the instrument answers it.
  std::optional<std::int64_t> device_class;
  std::optional<std::uint32_t> device_options;
};

// What an instrument has beyond angles, distances and the ATR search, found by asking it at
// connect: a function it answers "not available" to is absent.
struct capabilities {
  bool gyro = false;              // a north-seeking gyro (north_seek)
  bool levelling_device = false;  // a motorised levelling base (level, read_level)
  bool power_search = false;      // a wide search with a distance band (power_search)
  // ATR lock, following the prism by itself (lock_in, start_tracking). Without it the driver
  // sights the prism with the ATR before every measurement, at a lower rate.
  bool lock = false;
};

struct level_status {
  bool level = false;            // within the compensator's working range
  double cross_tilt_rad = 0.0;   // transverse axis inclination
  double length_tilt_rad = 0.0;  // line-of-sight axis inclination
  double compensator_range_rad = 0.0;
  // The circle reading the tilt was read at, when known (a compensator reading): its two
  // components turn with the alidade, the tilt of the instrument's base does not.
  std::optional<double> hz;
};

// Result of a gyro north seek. The gyro's north-seeking result: at circle reading `hz` the
// telescope pointed to gyro azimuth `gyro_azimuth` (gyro north + the gyro constant = true north).
struct north_seek_result {
  double hz = 0.0;
  double gyro_azimuth = 0.0;
  double sigma = 0.0;  // the gyro's own estimate of this run's sigma, radians
  std::chrono::milliseconds duration{0};
};

// A search window centred on the current pointing, half-widths in radians.
struct search_window {
  double hz_half_width = 0.0;
  double v_half_width = 0.0;
};

struct measurement {
  double hz = 0.0;              // rad, clockwise circle reading
  double v = 0.0;               // rad, zenith angle
  std::optional<double> slope;  // m; empty when only angles came back (rc 1285)
  double cross_incline = 0.0;
  double length_incline = 0.0;
  clock::time_point measured_at;  // measurement epoch (instrument time mapped to UTC, or receipt
                                  // time minus the configured latency)
  clock::time_point received_at;  // when the reply's last byte arrived
  // The instrument answered with a warning that still carried data (angles not fully corrected,
  // say): the measurement is usable, the fix is flagged.
  bool warning = false;
};

enum class edm_mode : std::uint8_t { single_standard, single_fast, tracking_continuous };

class instrument {
 public:
  virtual ~instrument() = default;

  virtual boost::asio::awaitable<result<void>> connect() = 0;
  virtual void close() = 0;
  virtual bool is_connected() const = 0;

  virtual boost::asio::awaitable<result<identity>> identify() = 0;

  // Levelling device (vendor extension): start levelling and wait until level or failed.
  virtual boost::asio::awaitable<result<level_status>> level() = 0;
  virtual boost::asio::awaitable<result<level_status>> read_level() = 0;

  // Which of the optional functions this instrument has (asks it; the link must be up).
  virtual boost::asio::awaitable<result<capabilities>> probe() = 0;

  // Without a levelling device: the compensator's reading of the standing axis's tilt, from an
  // angle measurement. `level` says the instrument corrected the angles for it in full;
  // `compensator_range_rad` is 0 (the station compares with its configured range).
  virtual boost::asio::awaitable<result<level_status>> read_compensator() = 0;

  // Gyro (vendor extension): run one north seek and wait for its result.
  virtual boost::asio::awaitable<result<north_seek_result>> north_seek() = 0;

  virtual boost::asio::awaitable<result<void>> point_at(double hz, double v) = 0;
  virtual boost::asio::awaitable<result<void>> fine_adjust(search_window window) = 0;
  virtual boost::asio::awaitable<result<void>> search(search_window window) = 0;
  virtual boost::asio::awaitable<result<void>> power_search(search_window window,
                                                            double min_range_m,
                                                            double max_range_m) = 0;
  virtual boost::asio::awaitable<result<void>> lock_in() = 0;
  virtual boost::asio::awaitable<result<bool>> lock_status() = 0;

  // One measurement of angles and distance at the current pointing (or of the locked prism).
  virtual boost::asio::awaitable<result<measurement>> measure() = 0;
  virtual boost::asio::awaitable<result<void>> start_tracking() = 0;
  virtual boost::asio::awaitable<result<void>> stop_tracking() = 0;

  virtual boost::asio::awaitable<result<void>> set_prism_constant(double metres) = 0;
  virtual boost::asio::awaitable<result<void>> set_edm_mode(edm_mode mode) = 0;

  // How often the instrument was seen to restart (a reboot: its clock went back), ever.
  virtual std::uint64_t restarts() const = 0;
};

}  // namespace gyrorts::drivers

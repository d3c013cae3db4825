// geocom_instrument.hpp: drivers::instrument over GeoCOM (published RPCs plus the vendor
// extensions).
#pragma once

#include "drivers/geocom/client.hpp"
#include "drivers/geocom/config.hpp"
#include "drivers/geocom/time_mapper.hpp"
#include "drivers/geocom/typed_reply.hpp"
#include "drivers/instrument.hpp"

#include <boost/asio/any_io_executor.hpp>

#include <optional>
#include <utility>

namespace gyrorts::geocom {

// Every operation is a short sequence of RPCs (see docs/geocom.md, "Operations"). The settings
// the service relies on (double precision, prism constant, EDM mode) are sent again whenever the
// link was opened anew or the instrument restarted, before the next request. Run its
// coroutines on executor() (the client's strand). Warnings (rc severity warning) do not fail an
// operation; measure() reports them in measurement::warning. Search windows are given
// as half-widths; GeoCOM's search ranges are full widths, so they are sent doubled.
class geocom_instrument final : public drivers::instrument {
 public:
  geocom_instrument(boost::asio::any_io_executor executor, config settings);

  geocom_client::executor_type executor() const { return client_.get_executor(); }
  geocom_client& client() noexcept { return client_; }
  const time_mapper& times() const noexcept { return times_; }

  boost::asio::awaitable<drivers::result<void>> connect() override;
  void close() override;
  bool is_connected() const override;

  boost::asio::awaitable<drivers::result<drivers::identity>> identify() override;

  boost::asio::awaitable<drivers::result<drivers::level_status>> level() override;
  boost::asio::awaitable<drivers::result<drivers::level_status>> read_level() override;
  boost::asio::awaitable<drivers::result<drivers::north_seek_result>> north_seek() override;
  boost::asio::awaitable<drivers::result<drivers::capabilities>> probe() override;
  boost::asio::awaitable<drivers::result<drivers::level_status>> read_compensator() override;

  boost::asio::awaitable<drivers::result<void>> point_at(double hz, double v) override;
  boost::asio::awaitable<drivers::result<void>> fine_adjust(drivers::search_window window) override;
  boost::asio::awaitable<drivers::result<void>> search(drivers::search_window window) override;
  boost::asio::awaitable<drivers::result<void>> power_search(drivers::search_window window,
                                                             double min_range_m,
                                                             double max_range_m) override;
  boost::asio::awaitable<drivers::result<void>> lock_in() override;
  boost::asio::awaitable<drivers::result<bool>> lock_status() override;

  boost::asio::awaitable<drivers::result<drivers::measurement>> measure() override;
  boost::asio::awaitable<drivers::result<void>> start_tracking() override;
  boost::asio::awaitable<drivers::result<void>> stop_tracking() override;

  boost::asio::awaitable<drivers::result<void>> set_prism_constant(double metres) override;
  boost::asio::awaitable<drivers::result<void>> set_edm_mode(drivers::edm_mode mode) override;
  std::uint64_t restarts() const override { return times_.restarts(); }

 private:
  // Sends a request whose reply is only an rc; ok and warnings succeed.
  boost::asio::awaitable<drivers::result<void>> simple(request message,
                                                       std::chrono::milliseconds timeout);
  template <class Parser>
  auto typed(request message, std::chrono::milliseconds timeout, Parser parse)
      -> boost::asio::awaitable<decltype(parse(std::declval<const reply&>()))>;
  boost::asio::awaitable<void> pause(std::chrono::milliseconds delay);
  // Before every request: a link that is down is opened again, and on a link opened since the
  // settings were last sent (or an instrument that restarted since), the settings are sent again.
  boost::asio::awaitable<drivers::result<void>> settle();
  // Nothing for settle() to do (checked without a coroutine: the common case of every request).
  bool settled() const noexcept;
  // Sends every setting the service relies on: double precision, and the prism constant and EDM
  // mode last set.
  boost::asio::awaitable<drivers::result<void>> apply_settings();
  // A measurement by TMC_GetSimpleMea (and TMC_GetAngle1 for the tilt), for an instrument that
  // has no TMC_GetFullMeas.
  boost::asio::awaitable<drivers::result<drivers::measurement>> measure_simple();
  // Without a lock: AUT_FineAdjust over a small window, which centres the telescope on the prism
  // (the ATR's positioning) before a measurement.
  boost::asio::awaitable<drivers::result<void>> sight();

  geocom_client client_;
  time_mapper times_;
  bool tracking_ = false;
  // The volatile settings, as last set through this object, and when they were last sent.
  std::optional<double> prism_constant_;
  std::optional<drivers::edm_mode> edm_mode_;
  std::pair<std::uint64_t, std::uint64_t> settings_sent_for_{0, 0};  // links opened, restarts
  bool applying_ = false;
  bool full_meas_ = true;  // false once the instrument answered TMC_GetFullMeas "not available"
  std::pair<double, double> incline_{0.0, 0.0};  // the last tilt read (cross, length), rad
  std::uint64_t simple_measurements_ = 0;        // TMC_GetSimpleMea measurements since the connect
  bool lock_ = true;       // false once the instrument is found to have no ATR lock
  bool sighting_ = false;  // tracking without a lock: a sight before every measurement
};

}  // namespace gyrorts::geocom

// fusion_sink.hpp: the fused tracks between the stations' fixes and the outputs (stream, MQTT,
// store, events); the periodic release of what waited.
#pragma once

#include "service/fix.hpp"
#include "service/fusion/fused_tracks.hpp"
#include "service/hub/fix_hub.hpp"
#include "service/station/station.hpp"
#include "service/station_event.hpp"
#include "service/target_fix.hpp"

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace gyrorts::app {

struct fusion_outputs {
  service::fix_hub* hub = nullptr;
  // Each fused fix after the hub made its frame (MQTT, the store); may be empty.
  std::function<void(const service::target_fix&, const service::shared_frame&)> on_fused;
  std::function<void(const service::station_event&)> on_event;      // the consistency alerts
  std::function<std::string(const std::string& station)> state_of;  // a station's state now
};

class fusion_sink {
 public:
  fusion_sink(std::vector<std::string> targets, const service::fusion::fusion_params& params,
              service::site_model model, fusion_outputs outputs);

  bool active() const { return !tracks_.empty(); }
  // From any station strand: a station's fix.
  void on_fix(const service::fix& f);
  // Releases, every `period`, what waited longer than the reorder window, until stop().
  void start(boost::asio::any_io_executor ex, std::chrono::milliseconds period);
  void stop();

  std::vector<service::fusion::track_stats> stats() const { return tracks_.stats(); }
  // Prometheus text of the fused tracks' counters (empty when nothing is fused).
  std::string metrics_text() const;

 private:
  void emit(const service::fusion::fusion_output& out);
  void arm();

  service::fusion::fused_tracks tracks_;
  service::fusion::fusion_params params_;
  std::mutex model_mutex_;
  service::site_model model_;
  fusion_outputs outputs_;
  std::unique_ptr<boost::asio::steady_timer> timer_;
  std::chrono::milliseconds period_{100};
  std::atomic<bool> stopped_{false};
};

}  // namespace gyrorts::app

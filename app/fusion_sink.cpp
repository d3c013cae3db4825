// fusion_sink.cpp: fused fixes to the hub and the other outputs; alerts as events of both stations.
#include "app/fusion_sink.hpp"

#include "api/metrics.hpp"
#include "service/fusion/fused_json.hpp"

#include <sstream>

namespace gyrorts::app {

namespace asio = boost::asio;

fusion_sink::fusion_sink(std::vector<std::string> targets,
                         const service::fusion::fusion_params& params, service::site_model model,
                         fusion_outputs outputs)
    : tracks_(targets, params),
      params_(params),
      model_(std::move(model)),
      outputs_(std::move(outputs)) {}

void fusion_sink::on_fix(const service::fix& f) {
  if (!tracks_.fuses(f.target)) return;
  emit(tracks_.add(f));
}

void fusion_sink::emit(const service::fusion::fusion_output& out) {
  for (const auto& f : out.fixes) {
    service::geodetic_position g;
    {
      std::lock_guard lock(model_mutex_);
      g = model_.geodetic_of({f.position.x(), f.position.y(), f.position.z()});
    }
    auto record = service::fusion::target_fix_of(f, g);
    service::shared_frame frame;
    if (outputs_.hub)
      frame = outputs_.hub->publish_target(f.target, f.t,
                                           service::fusion::target_fix_to_json(record).dump());
    if (outputs_.on_fused) outputs_.on_fused(record, frame);
  }
  if (!outputs_.on_event) return;
  for (const auto& a : out.alerts)
    for (const auto& station : {a.station_a, a.station_b}) {
      service::station_event e;
      e.type = service::station_event::kind::alert;
      e.station = station;
      e.t = service::clock::now();
      e.state = outputs_.state_of ? outputs_.state_of(station) : std::string();
      e.from_state = e.state;
      e.reason = service::fusion::alert_text(a.target, a, params_.consistency.threshold);
      e.role = "fusion";
      outputs_.on_event(e);
    }
}

std::string fusion_sink::metrics_text() const {
  const auto all = stats();
  if (all.empty()) return {};
  std::ostringstream o;
  const auto family = [&](const char* name, const char* help, auto value_of) {
    o << "# HELP gyrorts_fused_" << name << " " << help << "\n# TYPE gyrorts_fused_" << name
      << " counter\n";
    for (const auto& t : all)
      o << "gyrorts_fused_" << name << "{target=\"" << api::escape_label(t.target) << "\"} "
        << value_of(t) << "\n";
  };
  family("fixes_total", "station fixes the fused track used",
         [](const auto& t) { return t.counters.taken; });
  family("late_total", "station fixes older than the track when they came (not used)",
         [](const auto& t) { return t.counters.late; });
  family("rejected_total", "station fixes the fused filter's gate refused",
         [](const auto& t) { return t.counters.rejected; });
  family("restarts_total", "times the track started again after a gap",
         [](const auto& t) { return t.counters.restarts; });
  return o.str();
}

void fusion_sink::start(asio::any_io_executor ex, std::chrono::milliseconds period) {
  if (!active()) return;
  period_ = period;
  timer_ = std::make_unique<asio::steady_timer>(ex);
  arm();
}

void fusion_sink::arm() {
  timer_->expires_after(period_);
  timer_->async_wait([this](const boost::system::error_code& ec) {
    if (ec || stopped_.load()) return;
    emit(tracks_.flush(service::clock::now()));
    arm();
  });
}

void fusion_sink::stop() {
  stopped_.store(true);
  if (timer_) timer_->cancel();
}

}  // namespace gyrorts::app

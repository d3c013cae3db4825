// publisher.hpp: the service's MQTT output: fixes, state changes and statuses through an outbox.
#pragma once

#include "drivers/mqtt/connection.hpp"
#include "service/hub/fix_hub.hpp"
#include "service/mqtt/in_flight.hpp"
#include "service/mqtt/mqtt_stats.hpp"
#include "service/mqtt/outbox.hpp"
#include "service/mqtt/topics.hpp"
#include "service/station_event.hpp"

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/awaitable.hpp>

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace gyrorts::service::mqtt {

struct publisher_options {
  // The broker and the session; the will is set here (the service status, "offline").
  drivers::mqtt::connection_options connection;
  std::string topic_prefix = "gyrorts";
  std::string site = "site";
  int qos = 1;
  std::size_t outbox_capacity = 10000;
  std::vector<std::string> stations;
  std::function<void(const std::string&)> log;  // one line, without the newline
};

// publish_fix() and publish_event() are called from the stations' threads: each takes a short
// lock, appends to the outbox and, when the publisher is not already woken, posts one wake-up to
// its strand. Nothing there waits for the broker; a full outbox drops its oldest message. The
// strand hands messages to the connection while it is up, at most `max_inflight` undelivered.
class publisher {
 public:
  publisher(boost::asio::any_io_executor executor, publisher_options options);
  ~publisher();
  publisher(const publisher&) = delete;
  publisher& operator=(const publisher&) = delete;

  // Connects (and keeps reconnecting).
  void start();
  // A fix frame of the hub, on {prefix}/{site}/{station}/fix.
  void publish_fix(const shared_frame& frame);
  // A target frame of the hub (a fused track's fix), on {prefix}/{site}/target/{target}.
  void publish_target(const shared_frame& frame);
  // A state change, retained on .../state (its hub frame), and the station's status when it
  // changes; other events are not published.
  void publish_event(const station_event& event, const shared_frame& frame);
  // Every station "offline", the service "offline", waits until the broker has them all (at most
  // `grace`), then disconnects cleanly. Later publish calls are ignored.
  boost::asio::awaitable<void> shutdown(std::chrono::milliseconds grace);

  mqtt_stats stats() const;
  const topic_names& topics() const { return topics_; }

 private:
  void enqueue(outbox_message m);
  void enqueue_status(const std::string& station, std::string_view status);
  void wake();
  void flush();
  void on_connected();
  void on_disconnected();
  void on_delivered(int mid);
  void log_drops();
  boost::asio::awaitable<void> drain_and_stop(std::chrono::milliseconds grace);
  void log(const std::string& line) const;

  boost::asio::any_io_executor strand_;
  publisher_options options_;
  topic_names topics_;
  std::unique_ptr<drivers::mqtt::connection> connection_;

  mutable std::mutex mutex_;  // guards outbox_, status_, wake_pending_, closed_
  outbox outbox_;
  std::map<std::string, std::string, std::less<>> status_;  // station -> "online"/"offline"
  bool wake_pending_ = false;
  bool closed_ = false;

  // The strand's own.
  in_flight in_flight_;
  std::uint64_t drops_logged_ = 0;
  std::chrono::steady_clock::time_point last_drop_log_{};

  std::atomic<bool> connected_{false};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> lost_qos0_{0};
  std::atomic<std::uint64_t> in_flight_count_{0};
};

}  // namespace gyrorts::service::mqtt

// publisher.cpp: outbox, in-flight window and statuses of the MQTT output, on one strand.
#include "service/mqtt/publisher.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/use_awaitable.hpp>

namespace gyrorts::service::mqtt {

namespace asio = boost::asio;

namespace {

constexpr std::string_view online = "online";
constexpr std::string_view offline = "offline";

std::shared_ptr<const std::string> text(std::string_view s) {
  return std::make_shared<const std::string>(s);
}

// The frame's text, sharing the frame's ownership (no copy of the JSON).
std::shared_ptr<const std::string> text_of(const shared_frame& frame) {
  return std::shared_ptr<const std::string>(frame, &frame->text);
}

}  // namespace

publisher::publisher(asio::any_io_executor executor, publisher_options options)
    : strand_(asio::make_strand(std::move(executor))),
      options_(std::move(options)),
      topics_(options_.topic_prefix, options_.site),
      outbox_(options_.outbox_capacity),
      in_flight_(static_cast<std::size_t>(options_.connection.max_inflight), options_.qos) {
  for (const auto& s : options_.stations) status_[s] = std::string(offline);
  auto conn = options_.connection;
  conn.will =
      drivers::mqtt::last_will{topics_.service_status(), std::string(offline), options_.qos, true};
  drivers::mqtt::connection_events events;
  events.connected = [this](bool) {
    on_connected();
  };
  events.disconnected = [this](const std::string&) {
    on_disconnected();
  };
  events.delivered = [this](int mid) {
    on_delivered(mid);
  };
  events.log = [this](const std::string& line) {
    log(line);
  };
  connection_ = std::make_unique<drivers::mqtt::connection>(strand_, std::move(conn), events);
}

publisher::~publisher() = default;

void publisher::log(const std::string& line) const {
  if (options_.log) options_.log("mqtt: " + line);
}

void publisher::start() {
  asio::post(strand_, [this] { connection_->start(); });
}

void publisher::publish_fix(const shared_frame& frame) {
  if (!frame) return;
  enqueue({topics_.fix(frame->station), text_of(frame), false});
}

void publisher::publish_target(const shared_frame& frame) {
  if (!frame) return;
  enqueue({topics_.target(frame->target), text_of(frame), false});
}

void publisher::publish_event(const station_event& event, const shared_frame& frame) {
  if (event.type != station_event::kind::state_change || !frame) return;
  enqueue({topics_.state(event.station), text_of(frame), true});
  enqueue_status(event.station, status_of_state(event.state));
}

void publisher::enqueue_status(const std::string& station, std::string_view status) {
  {
    const std::lock_guard lock(mutex_);
    if (closed_) return;
    auto& known = status_[station];
    if (known == status) return;
    known = std::string(status);
  }
  enqueue({topics_.status(station), text(status), true});
}

void publisher::enqueue(outbox_message m) {
  bool wake_now = false;
  {
    const std::lock_guard lock(mutex_);
    if (closed_) return;
    outbox_.push(std::move(m));
    wake_now = !wake_pending_;
    wake_pending_ = true;
  }
  if (wake_now) wake();
}

void publisher::wake() {
  asio::post(strand_, [this] {
    {
      const std::lock_guard lock(mutex_);
      wake_pending_ = false;
    }
    flush();
  });
}

// On the strand: hands messages to the connection while it is up and the window has room.
void publisher::flush() {
  log_drops();
  while (connection_->connected() && in_flight_.has_room()) {
    std::optional<outbox_message> m;
    {
      const std::lock_guard lock(mutex_);
      m = outbox_.pop();
    }
    if (!m) break;
    const auto mid = connection_->publish(m->topic, *m->payload, options_.qos, m->retain);
    if (!mid) {
      const std::lock_guard lock(mutex_);
      outbox_.push_front(std::move(*m));
      break;
    }
    if (in_flight_.sent(*mid)) ++published_;
  }
  in_flight_count_.store(in_flight_.size());
}

void publisher::log_drops() {
  std::uint64_t dropped = 0;
  std::size_t capacity = 0;
  {
    const std::lock_guard lock(mutex_);
    dropped = outbox_.dropped();
    capacity = outbox_.capacity();
  }
  dropped += lost_qos0_.load();
  if (dropped == drops_logged_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drops_logged_ != 0 && now - last_drop_log_ < std::chrono::seconds(10)) return;
  log("outbox full (" + std::to_string(capacity) + " messages" +
      (connection_->connected() ? "" : ", broker not connected") + "): dropped " +
      std::to_string(dropped - drops_logged_) + " oldest message(s), " + std::to_string(dropped) +
      " in all (gyrorts_mqtt_dropped_total)");
  drops_logged_ = dropped;
  last_drop_log_ = now;
}

void publisher::on_connected() {
  connected_.store(true);
  // After a reconnect the broker may have published the will: say again what is true now.
  std::vector<std::pair<std::string, std::string>> statuses;
  bool closed = false;
  {
    const std::lock_guard lock(mutex_);
    statuses.assign(status_.begin(), status_.end());
    closed = closed_;
  }
  const auto publish_now = [this](const std::string& topic, std::string_view payload) {
    if (const auto mid = connection_->publish(topic, payload, options_.qos, true))
      if (in_flight_.sent(*mid)) ++published_;
  };
  publish_now(topics_.service_status(), closed ? offline : online);
  for (const auto& [station, status] : statuses) publish_now(topics_.status(station), status);
  // The wake-up, not a direct flush: this runs inside libmosquitto's callback.
  wake();
}

void publisher::on_disconnected() {
  connected_.store(false);
  lost_qos0_ += in_flight_.connection_lost();
  in_flight_count_.store(in_flight_.size());
}

void publisher::on_delivered(int mid) {
  if (in_flight_.delivered(mid)) ++published_;
  in_flight_count_.store(in_flight_.size());
  if (in_flight_.size() + 1 == in_flight_.window()) wake();  // room again
}

asio::awaitable<void> publisher::shutdown(std::chrono::milliseconds grace) {
  co_await asio::co_spawn(strand_, drain_and_stop(grace), asio::use_awaitable);
}

asio::awaitable<void> publisher::drain_and_stop(std::chrono::milliseconds grace) {
  std::vector<std::string> stations;
  {
    const std::lock_guard lock(mutex_);
    for (const auto& [station, status] : status_) stations.push_back(station);
  }
  for (const auto& s : stations) enqueue_status(s, offline);
  enqueue({topics_.service_status(), text(offline), true});
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
  }
  flush();
  const auto deadline = std::chrono::steady_clock::now() + grace;
  asio::steady_timer timer(strand_);
  for (;;) {
    bool empty = false;
    {
      const std::lock_guard lock(mutex_);
      empty = outbox_.empty();
    }
    if (empty && in_flight_.empty()) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      const std::lock_guard lock(mutex_);
      log(std::to_string(outbox_.size() + in_flight_.size()) +
          " message(s) not delivered at shutdown (the broker did not take them within " +
          std::to_string(grace.count()) + " ms)");
      break;
    }
    flush();
    timer.expires_after(std::chrono::milliseconds(10));
    co_await timer.async_wait(asio::use_awaitable);
  }
  connection_->stop();
  connected_.store(false);
}

mqtt_stats publisher::stats() const {
  mqtt_stats s;
  s.connected = connected_.load();
  s.published = published_.load();
  s.in_flight = in_flight_count_.load();
  s.connections = connection_->connections();
  const std::lock_guard lock(mutex_);
  s.dropped = outbox_.dropped() + lost_qos0_.load();
  s.queued = outbox_.size();
  return s;
}

}  // namespace gyrorts::service::mqtt

// fix_hub.hpp: serialises each fix and station event once and fans it out to stream subscribers.
#pragma once

#include "service/fix.hpp"
#include "service/hub/fix_json_writer.hpp"
#include "service/station_event.hpp"

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/awaitable.hpp>
#include <boost/asio/experimental/concurrent_channel.hpp>
#include <boost/system/error_code.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::service {

// One stream message, serialised once and shared by every subscriber.
struct stream_frame {
  enum class kind : std::uint8_t { fix, state, target };  // target: a fused track's fix
  kind type = kind::fix;
  std::string station;
  std::string target;             // fix and target frames
  std::int64_t seq = 0;           // fix frames only
  clock::time_point t;            // measurement epoch (fix) or event time (state)
  clock::time_point received_at;  // fix frames: when the instrument's reply arrived
  std::string text;               // the JSON message
};
// (Not named frame_ptr: GCC 12 uses that name inside every coroutine frame, -Wshadow.)
using shared_frame = std::shared_ptr<const stream_frame>;

// Which frames a subscriber wants; an empty field matches everything. State frames are matched on
// the station only, target frames (fused tracks, made of several stations) on the target only.
struct stream_filter {
  std::string station;
  std::string target;
  bool matches(const stream_frame& frame) const;
};

// The replay memory keeps, per station, the fixes of the last `ring_span` of measurement epochs
// and at most `ring_capacity` of them (0: no limit of its own); both limits apply. With neither,
// ring_capacity_per_second fixes for each second of the span are the count limit, whatever the
// clocks do.
struct hub_options {
  std::size_t ring_capacity = 0;        // most fixes kept per station for `since` replay; 0: none
  std::size_t subscriber_queue = 1024;  // frames a subscriber may fall behind before it is dropped
  std::chrono::seconds ring_span{300};  // fixes kept per station, by epoch; 0: no time limit
};

// The count limit when only a time span is given: 50 fixes a second (a station measures at most at
// 20 Hz), so that a clock that steps back cannot make the memory grow without bound.
inline constexpr std::size_t ring_capacity_per_second = 50;

// Latency from measurement epoch to publication, Prometheus-style cumulative buckets (seconds).
inline constexpr std::array<double, 10> latency_buckets{0.005, 0.01, 0.025, 0.05, 0.1,
                                                        0.25,  0.5,  1.0,   2.5,  5.0};

struct station_stream_stats {
  std::string station;
  std::uint64_t fixes = 0;
  std::int64_t last_seq = 0;
  double fix_rate_hz = 0.0;  // over the last 10 s of measurement epochs
};

struct hub_stats {
  std::uint64_t fixes = 0;
  std::uint64_t events = 0;
  std::uint64_t subscribers = 0;  // live now
  std::uint64_t dropped = 0;      // subscribers dropped for being slow, since start
  // latency_counts[i]: fixes with latency in (bucket i-1, bucket i]; the last one: above 5 s.
  std::array<std::uint64_t, latency_buckets.size() + 1> latency_counts{};
  double latency_sum = 0.0;  // seconds
  std::vector<station_stream_stats> stations;
};

class fix_hub;

// One subscriber's bounded queue. The subscriber awaits next() on its own executor; the hub only
// ever try-sends into the queue and drops the subscriber when it is full.
class subscription {
 public:
  using channel =
      boost::asio::experimental::concurrent_channel<void(boost::system::error_code, shared_frame)>;
  subscription(boost::asio::any_io_executor ex, stream_filter filter, std::size_t capacity);

  // The next frame, or nullptr once the subscription ended (dropped, hub closed, or cancel()).
  boost::asio::awaitable<shared_frame> next();
  // Moves the frames already queued (at most `max`) to the end of `out` without waiting; returns
  // how many. A subscriber that fell behind takes its backlog in one go instead of one wake-up per
  // frame.
  std::size_t drain(std::vector<shared_frame>& out, std::size_t max);
  // True when the hub dropped this subscriber because its queue was full.
  bool dropped() const { return dropped_.load(); }
  // Ends the subscription (next() returns nullptr); the hub forgets it on its next publish.
  void cancel();
  const stream_filter& filter() const { return filter_; }

 private:
  friend class fix_hub;
  enum class offer_result : std::uint8_t { queued, full, ended };
  offer_result offer(const shared_frame& frame);

  stream_filter filter_;
  channel channel_;
  std::atomic<bool> dropped_{false};
  std::atomic<bool> ended_{false};
};

// Thread-safe: publish() from any station strand, subscribe()/replay()/stats() from the api.
// publish() never blocks on a subscriber and never waits for one.
class fix_hub {
 public:
  explicit fix_hub(hub_options options = {});

  // Each returns the frame it made, for the other outputs of the same text (MQTT).
  shared_frame publish(const fix& value);
  shared_frame publish(const station_event& event);
  // A fused track's fix (its JSON text made by the caller): streamed, not kept for replay.
  shared_frame publish_target(const std::string& target, clock::time_point t, std::string text);

  std::shared_ptr<subscription> subscribe(boost::asio::any_io_executor ex, stream_filter filter);

  // The fix frames of `station` with seq > since (and of `target`, when not empty), oldest first,
  // from memory; nullopt when memory does not reach back to `since` (then ask the store). Each is
  // written again from what the memory keeps: the same text as the live frame; its received_at is
  // not kept (it is the epoch).
  std::optional<std::vector<shared_frame>> replay(std::string_view station, std::string_view target,
                                                  std::int64_t since) const;

  // Shutdown: every subscription ends (next() returns nullptr); later subscribers end at once.
  void close();

  hub_stats stats() const;

 private:
  // What replay needs of one fix (the values its frame is written from, the target by its index
  // in the station's list): 136 bytes, where the frame's text is about 550.
  struct replay_record {
    fix_frame_values values;
    std::uint32_t target = 0;
  };
  struct station_ring {
    std::deque<replay_record> records;
    std::vector<std::string> targets;  // the station's targets, in the order first seen
    std::uint64_t fixes = 0;
    std::int64_t last_seq = 0;
  };
  void remember(station_ring& ring, const fix& value);
  void fan_out(const shared_frame& frame);

  hub_options options_;
  std::size_t ring_limit_;  // the count limit in effect
  mutable std::mutex mutex_;
  bool closed_ = false;
  std::map<std::string, station_ring, std::less<>> rings_;
  std::vector<std::weak_ptr<subscription>> subscribers_;
  std::uint64_t fixes_ = 0;
  std::uint64_t events_ = 0;
  std::uint64_t dropped_ = 0;
  std::array<std::uint64_t, latency_buckets.size() + 1> latency_counts_{};
  double latency_sum_ = 0.0;
};

}  // namespace gyrorts::service

// fix_hub.cpp: one serialisation per fix or event, a replay memory per station, non-blocking
// fan-out.
#include "service/hub/fix_hub.hpp"

#include "drivers/use_tuple.hpp"
#include "service/hub/fix_json.hpp"

#include <boost/asio/use_awaitable.hpp>

#include <algorithm>
#include <chrono>

namespace gyrorts::service {

bool stream_filter::matches(const stream_frame& frame) const {
  if (frame.type == stream_frame::kind::target) return target.empty() || target == frame.target;
  if (!station.empty() && station != frame.station) return false;
  if (frame.type == stream_frame::kind::fix && !target.empty() && target != frame.target)
    return false;
  return true;
}

subscription::subscription(boost::asio::any_io_executor ex, stream_filter filter,
                           std::size_t capacity)
    : filter_(std::move(filter)), channel_(std::move(ex), capacity) {}

boost::asio::awaitable<shared_frame> subscription::next() {
  if (ended_.load()) co_return nullptr;
  auto [ec, frame] = co_await channel_.async_receive(drivers::use_tuple);
  if (ec || ended_.load()) co_return nullptr;
  co_return frame;
}

std::size_t subscription::drain(std::vector<shared_frame>& out, std::size_t max) {
  std::size_t taken = 0;
  bool more = true;
  while (more && taken < max && !ended_.load()) {
    more = channel_.try_receive([&](boost::system::error_code ec, shared_frame frame) {
      if (ec || !frame) {
        more = false;  // closed: next() reports the end
        return;
      }
      out.push_back(std::move(frame));
      ++taken;
    }) && more;
  }
  return taken;
}

void subscription::cancel() {
  ended_.store(true);
  channel_.close();
}

subscription::offer_result subscription::offer(const shared_frame& frame) {
  if (ended_.load()) return offer_result::ended;
  if (channel_.try_send(boost::system::error_code{}, frame)) return offer_result::queued;
  if (ended_.load()) return offer_result::ended;
  return offer_result::full;
}

namespace {

std::size_t ring_limit_of(const hub_options& o) {
  if (o.ring_capacity > 0) return o.ring_capacity;
  const auto seconds = static_cast<std::size_t>(std::max<std::int64_t>(1, o.ring_span.count()));
  return seconds * ring_capacity_per_second;
}

}  // namespace

fix_hub::fix_hub(hub_options options) : options_(options), ring_limit_(ring_limit_of(options)) {}

// Called with mutex_ held.
void fix_hub::remember(station_ring& ring, const fix& value) {
  replay_record record;
  record.values = frame_values_of(value);
  const auto known = std::find(ring.targets.begin(), ring.targets.end(), value.target);
  record.target = static_cast<std::uint32_t>(known - ring.targets.begin());
  if (known == ring.targets.end()) ring.targets.push_back(value.target);
  ring.records.push_back(record);
  while (ring.records.size() > ring_limit_) ring.records.pop_front();
  if (options_.ring_span.count() > 0) {
    const auto horizon = record.values.measured_at - options_.ring_span;
    while (ring.records.size() > 1 && ring.records.front().values.measured_at < horizon)
      ring.records.pop_front();
  }
}

shared_frame fix_hub::publish(const fix& value) {
  auto frame = std::make_shared<stream_frame>();
  frame->type = stream_frame::kind::fix;
  frame->station = value.station;
  frame->target = value.target;
  frame->seq = value.seq;
  frame->t = value.measured_at;
  frame->received_at = value.received_at;
  frame->text = fix_json(value);
  const double latency =
      std::max(0.0, std::chrono::duration<double>(clock::now() - value.measured_at).count());
  const auto bucket = static_cast<std::size_t>(
      std::lower_bound(latency_buckets.begin(), latency_buckets.end(), latency) -
      latency_buckets.begin());
  shared_frame shared = std::move(frame);

  const std::lock_guard lock(mutex_);
  ++fixes_;
  ++latency_counts_[bucket];
  latency_sum_ += latency;
  auto it = rings_.find(value.station);
  if (it == rings_.end()) it = rings_.emplace(value.station, station_ring{}).first;
  station_ring& ring = it->second;
  remember(ring, value);
  ++ring.fixes;
  ring.last_seq = std::max(ring.last_seq, value.seq);
  fan_out(shared);
  return shared;
}

shared_frame fix_hub::publish(const station_event& event) {
  auto frame = std::make_shared<stream_frame>();
  frame->type = stream_frame::kind::state;
  frame->station = event.station;
  frame->t = event.t;
  frame->text = event_to_json(event).dump();
  shared_frame shared = std::move(frame);

  const std::lock_guard lock(mutex_);
  ++events_;
  fan_out(shared);
  return shared;
}

shared_frame fix_hub::publish_target(const std::string& target, clock::time_point t,
                                     std::string text) {
  auto frame = std::make_shared<stream_frame>();
  frame->type = stream_frame::kind::target;
  frame->target = target;
  frame->t = t;
  frame->text = std::move(text);
  shared_frame shared = std::move(frame);

  const std::lock_guard lock(mutex_);
  fan_out(shared);
  return shared;
}

// Called with mutex_ held. try_send never blocks: a full queue drops the subscriber.
void fix_hub::fan_out(const shared_frame& frame) {
  std::erase_if(subscribers_, [&](const std::weak_ptr<subscription>& weak) {
    const auto sub = weak.lock();
    if (!sub) return true;
    if (!sub->filter_.matches(*frame)) return sub->ended_.load();
    switch (sub->offer(frame)) {
      case subscription::offer_result::queued:
        return false;
      case subscription::offer_result::ended:
        return true;
      case subscription::offer_result::full:
        break;
    }
    sub->dropped_.store(true);
    sub->cancel();
    ++dropped_;
    return true;
  });
}

std::shared_ptr<subscription> fix_hub::subscribe(boost::asio::any_io_executor ex,
                                                 stream_filter filter) {
  auto sub = std::make_shared<subscription>(std::move(ex), std::move(filter),
                                            std::max<std::size_t>(1, options_.subscriber_queue));
  const std::lock_guard lock(mutex_);
  if (closed_) {
    sub->cancel();
  } else {
    subscribers_.push_back(sub);
  }
  return sub;
}

std::optional<std::vector<shared_frame>> fix_hub::replay(std::string_view station,
                                                         std::string_view target,
                                                         std::int64_t since) const {
  // The records are copied under the lock and written out after it, so that a replay does not hold
  // up the stations' publishing for the time it takes to write thousands of frames.
  std::vector<replay_record> records;
  std::vector<std::string> targets;
  {
    const std::lock_guard lock(mutex_);
    const auto it = rings_.find(station);
    if (it == rings_.end()) return std::nullopt;
    const station_ring& ring = it->second;
    if (since >= ring.last_seq) return std::vector<shared_frame>{};  // nothing missed
    if (ring.records.empty() || since < ring.records.front().values.seq - 1) return std::nullopt;
    const auto first =
        std::upper_bound(ring.records.begin(), ring.records.end(), since,
                         [](std::int64_t s, const replay_record& r) { return s < r.values.seq; });
    std::optional<std::uint32_t> wanted;
    if (!target.empty()) {
      const auto known = std::find(ring.targets.begin(), ring.targets.end(), target);
      if (known == ring.targets.end()) return std::vector<shared_frame>{};
      wanted = static_cast<std::uint32_t>(known - ring.targets.begin());
    }
    for (auto r = first; r != ring.records.end(); ++r) {
      if (!wanted || r->target == *wanted) records.push_back(*r);
    }
    targets = ring.targets;
  }
  std::vector<shared_frame> out;
  out.reserve(records.size());
  for (const auto& r : records) {
    auto frame = std::make_shared<stream_frame>();
    frame->type = stream_frame::kind::fix;
    frame->station = std::string(station);
    frame->target = targets[r.target];
    frame->seq = r.values.seq;
    frame->t = r.values.measured_at;
    frame->received_at = r.values.measured_at;
    frame->text = fix_json(r.values, frame->station, frame->target);
    out.push_back(std::move(frame));
  }
  return out;
}

void fix_hub::close() {
  std::vector<std::shared_ptr<subscription>> live;
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
    for (const auto& weak : subscribers_) {
      if (auto sub = weak.lock()) live.push_back(std::move(sub));
    }
    subscribers_.clear();
  }
  for (const auto& sub : live) sub->cancel();
}

hub_stats fix_hub::stats() const {
  const auto horizon = clock::now() - std::chrono::seconds(10);
  hub_stats out;
  const std::lock_guard lock(mutex_);
  out.fixes = fixes_;
  out.events = events_;
  out.dropped = dropped_;
  out.latency_counts = latency_counts_;
  out.latency_sum = latency_sum_;
  for (const auto& weak : subscribers_) {
    if (const auto sub = weak.lock(); sub && !sub->ended_.load()) ++out.subscribers;
  }
  for (const auto& [name, ring] : rings_) {
    station_stream_stats s;
    s.station = name;
    s.fixes = ring.fixes;
    s.last_seq = ring.last_seq;
    std::size_t recent = 0;
    for (auto r = ring.records.rbegin();
         r != ring.records.rend() && r->values.measured_at >= horizon; ++r)
      ++recent;
    s.fix_rate_hz = static_cast<double>(recent) / 10.0;
    out.stations.push_back(std::move(s));
  }
  return out;
}

}  // namespace gyrorts::service

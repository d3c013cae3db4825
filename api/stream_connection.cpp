// stream_connection.cpp: the WebSocket stream: filters, `since` replay, live fan-out, close codes.
#include "api/connection.hpp"
#include "api/error_mapping.hpp"
#include "drivers/spawn_log.hpp"
#include "drivers/use_tuple.hpp"
#include "service/hub/fix_json.hpp"
#include "service/hub/fix_json_writer.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/this_coro.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/error.hpp>
#include <boost/beast/websocket/stream.hpp>

#include <algorithm>
#include <limits>
#include <vector>

namespace gyrorts::api {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using asio::use_awaitable;

namespace {

// Counts a stream client for as long as it is connected.
struct client_count {
  std::atomic<std::uint64_t>& n;
  explicit client_count(std::atomic<std::uint64_t>& c) : n(c) { n.fetch_add(1); }
  ~client_count() { n.fetch_sub(1); }
  client_count(const client_count&) = delete;
  client_count& operator=(const client_count&) = delete;
};

bool has_target(const nlohmann::json& targets, std::string_view id) {
  if (!targets.is_array()) return false;
  return std::any_of(targets.begin(), targets.end(), [&](const nlohmann::json& t) {
    const auto it = t.find("id");
    return t.is_object() && it != t.end() && it->is_string() && it->get<std::string>() == id;
  });
}

}  // namespace

asio::awaitable<void> connection::serve_stream(http_request req, const request_target& target,
                                               principal who) {
  const server_config& cfg = state_->config;
  const auto& query = target.query;
  filter_.station = std::string(query.get("station").value_or(""));
  filter_.target = std::string(query.get("target").value_or(""));
  const auto since = query.get_int("since", 0, std::numeric_limits<std::int64_t>::max());

  // Refusals are plain HTTP answers to the upgrade request.
  std::optional<service::failure> refusal;
  if (!since) {
    refusal = since.error();
  } else if (!filter_.station.empty()) {
    if (auto st = state_->service.station(filter_.station); !st) refusal = st.error();
  }
  if (!refusal && !filter_.target.empty() &&
      !has_target(state_->service.targets(), filter_.target)) {
    refusal =
        service::failure{service::errc::unknown_target, "unknown target '" + filter_.target + "'"};
  }
  if (refusal) {
    const http_error e = to_http(*refusal);
    co_await send_error_and_close(e.status, e.code, e.message);
    co_return;
  }

  phase_ = phase::streaming;
  stream_.expires_never();
  if (cfg.stream_send_buffer > 0) {
    boost::system::error_code ignored;
    stream_.socket().set_option(
        asio::socket_base::send_buffer_size(static_cast<int>(cfg.stream_send_buffer)), ignored);
  }
  ws_.emplace(std::move(stream_));
  websocket::stream_base::timeout timeouts{};
  timeouts.handshake_timeout = cfg.request_timeout;
  timeouts.idle_timeout = cfg.stream_idle_timeout;
  timeouts.keep_alive_pings = true;
  ws_->set_option(timeouts);
  ws_->set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(http::field::server, "gyrorts"); }));
  ws_->read_message_max(64 * 1024);
  ws_->text(true);
  auto [aec] = co_await ws_->async_accept(req, drivers::use_tuple);
  if (aec) co_return;
  state_->counters.count_response(101);
  const client_count counted(state_->counters.websocket_clients);
  state_->log("stream opened for " + who.name);

  // Subscribe before the replay so nothing published meanwhile is missed; duplicates are
  // skipped by sequence number.
  const auto executor = co_await asio::this_coro::executor;
  sub_ = state_->service.hub().subscribe(executor, filter_);
  if (stopping_) sub_->cancel();
  asio::co_spawn(
      executor, [self = shared_from_this()] { return self->read_loop(); },
      drivers::log_exception("gyrorts api: stream reader"));

  std::map<std::string, std::int64_t> replayed;
  bool ok = true;
  if (*since) {
    std::vector<std::string> ids;
    if (!filter_.station.empty()) {
      ids.push_back(filter_.station);
    } else {
      for (const auto& s : state_->service.stations()) ids.push_back(s.id);
    }
    ok = co_await replay(**since, ids, replayed);
  }

  // Live frames, in batches: whatever queued up while the last batch was being written goes out
  // under one watchdog and in one write, so a burst of fixes costs one system call and one wake-up
  // of the client instead of one per frame.
  std::vector<service::shared_frame> batch;
  batch.reserve(stream_batch_max);
  while (ok && !peer_closed_) {
    batch.clear();
    service::shared_frame first = co_await sub_->next();
    if (!first) break;
    batch.push_back(std::move(first));
    sub_->drain(batch, stream_batch_max - 1);
    ok = co_await write_live(batch, replayed);
  }
  sub_->cancel();

  if (ok && !peer_closed_ && ws_->is_open()) {
    websocket::close_reason reason;
    if (sub_->dropped()) {
      reason = {websocket::close_code::policy_error, "too slow: the stream queue overflowed"};
    } else {
      reason = {websocket::close_code::going_away, "server shutting down"};
    }
    co_await close_stream(reason);
  }
  state_->log("stream closed for " + who.name);
}

asio::awaitable<bool> connection::replay(std::int64_t since, const std::vector<std::string>& ids,
                                         std::map<std::string, std::int64_t>& replayed) {
  for (const auto& id : ids) {
    std::int64_t last = since;
    auto frames = state_->service.hub().replay(id, filter_.target, since);
    if (!frames) {
      // Memory does not reach back far enough: the store first, then memory for what the store
      // has not written yet.
      auto fixes =
          co_await state_->service.fixes_since(id, since, state_->config.stream_replay_limit);
      if (!fixes) {
        websocket::close_reason reason{websocket::close_code::internal_error,
                                       "replay failed: " + fixes.error().message.substr(0, 80)};
        co_await close_stream(reason);
        co_return false;
      }
      std::int64_t scanned = since;
      for (const auto& f : *fixes) {
        scanned = std::max(scanned, f.seq);
        if (!filter_.target.empty() && f.target != filter_.target) continue;
        if (f.seq <= last) continue;
        if (!co_await write_frame(service::fix_json(f))) co_return false;
        last = f.seq;
        state_->counters.replayed_frames.fetch_add(1);
      }
      frames = state_->service.hub().replay(id, filter_.target, scanned);
    }
    if (frames) {
      for (const auto& f : *frames) {
        if (f->seq <= last) continue;
        if (!co_await write_frame(f->text)) co_return false;
        last = f->seq;
        state_->counters.replayed_frames.fetch_add(1);
      }
    }
    replayed[id] = last;
  }
  co_return true;
}

// A timer that closes the socket unless cancelled within the write timeout: a client that does
// not take a message (or the close handshake) in time is cut off.
asio::steady_timer connection::watchdog(const asio::any_io_executor& ex) {
  asio::steady_timer timer(ex, state_->config.stream_write_timeout);
  timer.async_wait([weak = weak_from_this()](boost::system::error_code ec) {
    const auto self = weak.lock();
    if (ec || !self || !self->ws_) return;
    self->state_->log("stream write timed out: closing the connection");
    boost::system::error_code ignored;
    beast::get_lowest_layer(*self->ws_).socket().close(ignored);
  });
  return timer;
}

asio::awaitable<bool> connection::write_frame(const std::string& text) {
  auto timer = watchdog(co_await asio::this_coro::executor);
  const bool ok = co_await send_message(text);
  timer.cancel();
  co_return ok;
}

asio::awaitable<bool> connection::send_message(const std::string& text) {
  auto [ec, n] = co_await ws_->async_write(asio::buffer(text), drivers::use_tuple);
  if (ec) co_return false;
  state_->counters.websocket_frames_sent.fetch_add(1, std::memory_order_relaxed);
  co_return true;
}

asio::awaitable<bool> connection::write_live(const std::vector<service::shared_frame>& batch,
                                             const std::map<std::string, std::int64_t>& replayed) {
  auto timer = watchdog(co_await asio::this_coro::executor);
  // More than one: the messages are held and go to the socket in one write (one system call, one
  // TCP push) instead of one each.
  const bool hold = batch.size() > 1;
  if (hold) ws_->next_layer().hold();
  const auto skipped = [&](const service::stream_frame& frame) {
    if (frame.type != service::stream_frame::kind::fix) return false;
    const auto it = replayed.find(frame.station);
    return it != replayed.end() && frame.seq <= it->second;
  };
  bool ok = true;
  std::size_t sent = 0;
  for (const auto& frame : batch) {
    if (skipped(*frame)) continue;
    ok = co_await send_message(frame->text);
    if (!ok) break;
    ++sent;
  }
  if (hold) {
    const boost::system::error_code ec = co_await ws_->next_layer().flush();
    if (ec) ok = false;
  }
  // The latency to the frame handed to the socket: after the write.
  const auto now = service::clock::now();
  for (const auto& frame : batch) {
    if (sent == 0) break;
    if (skipped(*frame)) continue;
    --sent;
    if (ok && frame->type == service::stream_frame::kind::fix)
      state_->counters.record_stream_latency(now - frame->received_at);
  }
  timer.cancel();
  co_return ok;
}

asio::awaitable<void> connection::close_stream(const websocket::close_reason& reason) {
  auto timer = watchdog(co_await asio::this_coro::executor);
  // A failed close needs nothing more: the connection ends either way.
  (void)co_await ws_->async_close(reason, drivers::use_tuple);
  timer.cancel();
}

// Reads (and ignores) client messages so that pings, pongs and the close handshake are served.
asio::awaitable<void> connection::read_loop() {
  beast::flat_buffer buffer;
  for (;;) {
    auto [ec, n] = co_await ws_->async_read(buffer, drivers::use_tuple);
    if (ec) break;
    buffer.consume(buffer.size());
  }
  peer_closed_ = true;
  if (sub_) sub_->cancel();
}

}  // namespace gyrorts::api

// stream_clients.cpp: the WebSocket clients (Boost.Beast coroutines) and their cheap frame scan.
#include "tools/load/stream_clients.hpp"

#include "drivers/spawn_log.hpp"
#include "drivers/use_tuple.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/stream.hpp>

#include <charconv>
#include <chrono>

namespace gyrorts::load {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using asio::ip::tcp;

namespace {

std::int64_t digits(std::string_view s, std::size_t pos, std::size_t n) {
  if (pos + n > s.size()) return -1;
  std::int64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = s[pos + i];
    if (c < '0' || c > '9') return -1;
    v = v * 10 + (c - '0');
  }
  return v;
}

// The value of a top-level string field "key":"value" (the hub writes compact JSON).
std::string_view string_field(std::string_view text, std::string_view quoted_key) {
  const auto at = text.find(quoted_key);
  if (at == std::string_view::npos) return {};
  const auto begin = at + quoted_key.size();
  const auto end = text.find('"', begin);
  if (end == std::string_view::npos) return {};
  return text.substr(begin, end - begin);
}

}  // namespace

std::int64_t parse_utc_micros(std::string_view t) {
  // 2026-12-14T13:41:08.123456Z
  if (t.size() != 27 || t[4] != '-' || t[10] != 'T' || t[19] != '.' || t[26] != 'Z') return -1;
  const auto y = digits(t, 0, 4), mo = digits(t, 5, 2), d = digits(t, 8, 2);
  const auto h = digits(t, 11, 2), mi = digits(t, 14, 2), s = digits(t, 17, 2);
  const auto us = digits(t, 20, 6);
  if (y < 0 || mo < 1 || d < 1 || h < 0 || mi < 0 || s < 0 || us < 0) return -1;
  const std::chrono::year_month_day ymd{std::chrono::year{static_cast<int>(y)},
                                        std::chrono::month{static_cast<unsigned>(mo)},
                                        std::chrono::day{static_cast<unsigned>(d)}};
  if (!ymd.ok()) return -1;
  const auto days = std::chrono::sys_days{ymd}.time_since_epoch().count();
  return ((static_cast<std::int64_t>(days) * 24 + h) * 60 + mi) * 60'000'000 + s * 1'000'000 + us;
}

struct stream_clients::client {
  websocket::stream<beast::tcp_stream> ws;
  explicit client(asio::io_context& io) : ws(io) {}
};

stream_clients::stream_clients(std::string host, std::uint16_t port, std::string token,
                               std::size_t clients, std::size_t stations, const epoch_index& epochs,
                               double rate_hz)
    : host_(std::move(host)),
      port_(port),
      token_(std::move(token)),
      epochs_(epochs),
      // Half the tracking period (and at most 20 ms): the service's epoch of a fix is matched to
      // the nearest simulator epoch of its station.
      tolerance_us_(static_cast<std::int64_t>(std::min(20'000.0, 0.5e6 / rate_hz))),
      stats_(clients) {
  for (auto& s : stats_) s.last_seq.assign(stations, 0);
  for (std::size_t i = 0; i < clients; ++i) clients_.push_back(std::make_shared<client>(io_));
}

stream_clients::~stream_clients() {
  stop();
}

void stream_clients::start() {
  started_ = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    asio::co_spawn(
        io_,
        [this, i]() -> asio::awaitable<void> {
          auto c = clients_[i];
          auto& s = stats_[i];
          auto& lowest = beast::get_lowest_layer(c->ws);
          const tcp::endpoint at(asio::ip::make_address(host_), port_);
          auto [cec] = co_await lowest.async_connect(at, drivers::use_tuple);
          if (cec) {
            s.closed_early = true;
            s.close_reason = "connect: " + cec.message();
            handshakes_.fetch_add(1);
            co_return;
          }
          lowest.socket().set_option(tcp::no_delay(true));
          lowest.expires_never();
          c->ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
          c->ws.read_message_max(1 << 20);
          const std::string target = "/api/v1/stream?access_token=" + token_;
          auto [hec] = co_await c->ws.async_handshake(host_ + ":" + std::to_string(port_), target,
                                                      drivers::use_tuple);
          handshakes_.fetch_add(1);
          if (hec) {
            s.closed_early = true;
            s.close_reason = "handshake: " + hec.message();
            co_return;
          }
          s.connected = true;
          beast::flat_buffer buffer;
          for (;;) {
            auto [ec, n] = co_await c->ws.async_read(buffer, drivers::use_tuple);
            if (ec) {
              if (!stopping_.load()) {
                s.closed_early = true;
                s.closed_after_s =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - started_)
                        .count();
                const auto& r = c->ws.reason();
                s.close_reason =
                    ec.message() + (r.code != 0
                                        ? " (close " + std::to_string(r.code) + " " +
                                              std::string(r.reason.data(), r.reason.size()) + ")"
                                        : std::string());
              }
              co_return;
            }
            const auto data = buffer.cdata();
            on_message(s, std::string_view(static_cast<const char*>(data.data()), data.size()));
            buffer.consume(n);
          }
        },
        drivers::log_exception("gyrorts-load: stream client"));
  }
  thread_ = std::thread([this] { io_.run(); });
}

bool stream_clients::wait_connected(std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (handshakes_.load() < clients_.size()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

void stream_clients::on_message(client_stats& s, std::string_view text) {
  // Taken first: what the latency ends at.
  const std::int64_t now_us = epochs_.now_utc_us();
  if (text.find("\"type\":\"fix\"") == std::string_view::npos) {
    ++s.states;
    return;
  }
  const long station = station_index(string_field(text, "\"station\":\""));
  const auto t = parse_utc_micros(string_field(text, "\"t\":\""));
  const auto seq_at = text.find("\"seq\":");
  std::int64_t seq = 0;
  if (seq_at != std::string_view::npos) {
    const char* b = text.data() + seq_at + 6;
    std::from_chars(b, text.data() + text.size(), seq);
  }
  if (station < 0 || static_cast<std::size_t>(station) >= s.last_seq.size() || t < 0 || seq <= 0) {
    ++s.unparsed;
    return;
  }
  ++s.fixes;
  received_.fetch_add(1, std::memory_order_relaxed);
  auto& last = s.last_seq[static_cast<std::size_t>(station)];
  if (last != 0) {
    if (seq <= last) {
      ++s.out_of_order;
    } else if (seq > last + 1) {
      s.gaps += static_cast<std::uint64_t>(seq - last - 1);
      ++s.gap_events;
    }
  }
  if (seq > last) last = seq;
  if (!measuring_.load(std::memory_order_relaxed)) return;
  ++measured_;
  const auto epoch = epochs_.nearest(static_cast<std::size_t>(station), t, tolerance_us_);
  if (!epoch) {
    ++unmatched_;
    return;
  }
  end_to_end_.record(now_us - *epoch);
  epoch_error_.record(std::abs(t - *epoch));
}

void stream_clients::stop() {
  if (!thread_.joinable()) return;
  stopping_.store(true);
  asio::post(io_, [this] {
    for (auto& c : clients_) {
      boost::system::error_code ignored;
      beast::get_lowest_layer(c->ws).socket().close(ignored);
    }
  });
  // Give the reads a moment to see the close, then stop whatever is left.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  io_.stop();
  thread_.join();
}

stream_totals stream_clients::totals() const {
  stream_totals t;
  for (const auto& s : stats_) {
    t.fixes += s.fixes;
    t.states += s.states;
    t.gaps += s.gaps;
    t.gap_events += s.gap_events;
    t.out_of_order += s.out_of_order;
    t.unparsed += s.unparsed;
    t.connected += s.connected ? 1 : 0;
    t.closed_early += s.closed_early ? 1 : 0;
    if (!s.close_reason.empty()) t.close_reasons.push_back(s.close_reason);
    if (s.closed_early && (t.first_close_after_s < 0 || s.closed_after_s < t.first_close_after_s))
      t.first_close_after_s = s.closed_after_s;
  }
  return t;
}

}  // namespace gyrorts::load

// sim_farm.cpp: the in-process simulators, their GeoCOM sessions and the epoch index.
#include "tools/load/sim_farm.hpp"

#include "drivers/geocom/codec.hpp"
#include "drivers/sim/scene.hpp"
#include "drivers/spawn_log.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/redirect_error.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace gyrorts::load {

namespace asio = boost::asio;
using asio::ip::tcp;

epoch_index::epoch_index(std::size_t stations) {
  for (std::size_t i = 0; i < stations; ++i) rings_.push_back(std::make_unique<station_ring>());
}

void epoch_index::add(std::size_t station, std::int64_t utc_us) {
  auto& r = *rings_.at(station);
  const std::lock_guard lock(r.mutex);
  r.epochs[r.written % ring] = utc_us;
  ++r.written;
}

std::optional<std::int64_t> epoch_index::nearest(std::size_t station, std::int64_t t_us,
                                                 std::int64_t tolerance_us) const {
  if (station >= rings_.size()) return std::nullopt;
  const auto& r = *rings_[station];
  const std::lock_guard lock(r.mutex);
  std::optional<std::int64_t> best;
  const std::uint64_t n = std::min<std::uint64_t>(r.written, ring);
  for (std::uint64_t back = 1; back <= n; ++back) {
    const std::int64_t e = r.epochs[(r.written - back) % ring];
    const std::int64_t d = std::abs(e - t_us);
    if (d <= tolerance_us && (!best || d < std::abs(*best - t_us))) best = e;
    if (e < t_us - tolerance_us) break;  // epochs only get older from here
  }
  return best;
}

std::string station_id(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "load-%04zu", k + 1);
  return buf;
}

long station_index(std::string_view id) {
  constexpr std::string_view prefix = "load-";
  if (id.substr(0, prefix.size()) != prefix) return -1;
  long n = 0;
  const auto digits = id.substr(prefix.size());
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc{} || end != digits.data() + digits.size() || n < 1) return -1;
  return n - 1;
}

nlohmann::json load_scene(const nlohmann::json& base, std::size_t k, const farm_options& options) {
  nlohmann::json s = base;
  s["name"] = "load-" + std::to_string(k + 1);
  s["seed"] = base.value("seed", 1) + static_cast<int>(k);
  s["station"]["id"] = station_id(k);
  s["rts"]["max_rate_hz"] = options.rate_hz;
  s["rts"]["latency_ms"] = options.latency_ms;
  s["rts"]["tracking_skew_ms"] = 0;
  s["occlusions"] = nlohmann::json::array();
  return s;
}

struct sim_farm::instrument {
  std::size_t index = 0;
  std::unique_ptr<sim::simulator> sim;
  tcp::acceptor acceptor;
  std::shared_ptr<tcp::socket> current;
  std::uint64_t generation = 0;
  sim::sim_time latency{0};
  instrument(asio::io_context& io) : acceptor(io) {}
};

sim_farm::sim_farm(const farm_options& options, epoch_index& epochs) : epochs_(epochs) {
  const auto base = sim::read_scene_json(options.scene_path);
  for (std::size_t k = 0; k < options.stations; ++k) {
    auto in = std::make_unique<instrument>(io_);
    in->index = k;
    auto doc = load_scene(base, k, options);
    const sim::scene parsed = sim::parse_scene(doc);
    in->latency = sim::from_seconds(options.latency_ms / 1000.0);
    in->sim = std::make_unique<sim::simulator>(std::move(doc), parsed.seed, "");
    const auto port =
        static_cast<std::uint16_t>(options.port_base == 0 ? 0 : options.port_base + k);
    const tcp::endpoint at(asio::ip::make_address("127.0.0.1"), port);
    in->acceptor.open(at.protocol());
    in->acceptor.set_option(tcp::acceptor::reuse_address(true));
    in->acceptor.bind(at);
    in->acceptor.listen();
    ports_.push_back(in->acceptor.local_endpoint().port());
    instruments_.push_back(std::move(in));
  }
}

sim_farm::~sim_farm() {
  stop();
}

void sim_farm::start() {
  for (auto& in : instruments_)
    asio::co_spawn(io_, accept_loop(*in), drivers::log_exception("gyrorts-load: accept"));
  thread_ = std::thread([this] { io_.run(); });
}

void sim_farm::stop() {
  if (!thread_.joinable()) return;
  // Close everything; the sessions and accept loops then end and run() returns. A session still
  // waiting for a reply's time is cut short after 2 s.
  asio::post(io_, [this] {
    for (auto& in : instruments_) {
      boost::system::error_code ignored;
      in->acceptor.close(ignored);
      if (in->current) in->current->close(ignored);
    }
  });
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!io_.stopped() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  io_.stop();
  thread_.join();
}

asio::awaitable<void> sim_farm::accept_loop(instrument& in) {
  for (;;) {
    boost::system::error_code ec;
    tcp::socket socket =
        co_await in.acceptor.async_accept(asio::redirect_error(asio::use_awaitable, ec));
    if (ec) {
      if (!in.acceptor.is_open()) co_return;
      continue;
    }
    socket.set_option(tcp::no_delay(true), ec);
    if (in.current) {  // one client at a time, as on a serial line
      boost::system::error_code ignored;
      in.current->close(ignored);
    }
    in.sim->set_connected(true);
    asio::co_spawn(io_, session(in, std::move(socket), ++in.generation),
                   drivers::log_exception("gyrorts-load: session"));
  }
}

namespace {

// The RPC number of a request line "%R1Q,<rpc>,...", or 0.
unsigned rpc_of(std::string_view line) {
  constexpr std::string_view head = "%R1Q,";
  if (line.substr(0, head.size()) != head) return 0;
  unsigned rpc = 0;
  const auto* begin = line.data() + head.size();
  std::from_chars(begin, line.data() + line.size(), rpc);
  return rpc;
}

bool is_measurement(unsigned rpc) {
  // TMC_GetFullMeas, GetSimpleMea, QuickDist, GetCoordinate: a new epoch in tracking.
  return rpc == 2167 || rpc == 2108 || rpc == 2117 || rpc == 2082;
}

}  // namespace

asio::awaitable<void> sim_farm::session(instrument& in, tcp::socket plain,
                                        std::uint64_t generation) {
  auto socket = std::make_shared<tcp::socket>(std::move(plain));
  in.current = socket;
  geocom::line_framer framer;
  std::array<char, 4096> buffer{};
  asio::steady_timer timer(io_);
  for (;;) {
    boost::system::error_code ec;
    const std::size_t n = co_await socket->async_read_some(
        asio::buffer(buffer), asio::redirect_error(asio::use_awaitable, ec));
    if (ec || generation != in.generation) break;
    framer.feed(std::string_view(buffer.data(), n));
    while (auto line = framer.next()) {
      const unsigned rpc = *line ? rpc_of(**line) : 0;
      const sim::outgoing reply = in.sim->on_line(*line);
      requests_.fetch_add(1, std::memory_order_relaxed);
      if (is_measurement(rpc) && reply.send_at >= in.latency) {
        // The engine sends a measurement at its epoch plus the latency (docs/simulator.md).
        const auto epoch = in.sim->clock().to_utc(reply.send_at - in.latency);
        epochs_.add(in.index, epoch.time_since_epoch().count());
        measurements_.fetch_add(1, std::memory_order_relaxed);
      }
      const sim::sim_time now = in.sim->now();
      if (reply.send_at > now) {
        timer.expires_after(reply.send_at - now);
        co_await timer.async_wait(asio::redirect_error(asio::use_awaitable, ec));
      }
      if (generation != in.generation || !socket->is_open()) co_return;
      if (reply.bytes.empty()) continue;
      co_await asio::async_write(*socket, asio::buffer(reply.bytes),
                                 asio::redirect_error(asio::use_awaitable, ec));
      if (ec) break;
    }
    if (ec) break;
  }
  if (generation == in.generation) {
    boost::system::error_code ignored;
    socket->close(ignored);
    in.current.reset();
    in.sim->set_connected(false);
  }
}

}  // namespace gyrorts::load

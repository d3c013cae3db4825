// api_bench.cpp: the cost per fix of serialising it and of fanning it out to stream subscribers.
#include "service/hub/fix_hub.hpp"
#include "service/hub/fix_json.hpp"
#include "service/hub/fix_json_writer.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/detached.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>

#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

namespace {

using namespace gyrorts;

service::fix sample_fix() {
  service::fix f;
  f.station = "s1";
  f.target = "shearer";
  f.setup_id = 12;
  f.seq = 1;
  f.measured_at = service::clock::now();
  f.received_at = f.measured_at;
  f.position = {4012345.6789, 501234.5678, -432.1234};
  f.geodetic = {36.1302929123, 120.1234567891, -412.5123};
  f.covariance = {1.2e-5, 1e-7, 0, 1e-7, 3.4e-5, 0, 0, 0, 5.6e-6};
  f.velocity = {0.012, 0.21, -0.001};
  return f;
}

// Subscribers that count what they receive, on `io`.
std::vector<std::shared_ptr<service::subscription>> subscribe(service::fix_hub& hub,
                                                              boost::asio::io_context& io, int n,
                                                              std::atomic<std::uint64_t>& got) {
  std::vector<std::shared_ptr<service::subscription>> subs;
  for (int i = 0; i < n; ++i) {
    auto sub = hub.subscribe(io.get_executor(), {});
    boost::asio::co_spawn(
        io,
        [sub, &got]() -> boost::asio::awaitable<void> {
          while (co_await sub->next()) got.fetch_add(1, std::memory_order_relaxed);
        },
        boost::asio::detached);
    subs.push_back(std::move(sub));
  }
  return subs;
}

// fix_to_json + dump: the nlohmann::json form of the frame (what publish used before the writer).
void BM_fix_serialise(benchmark::State& state) {
  service::fix f = sample_fix();
  for (auto _ : state) {
    ++f.seq;
    std::string text = service::fix_to_json(f).dump();
    benchmark::DoNotOptimize(text);
  }
  state.counters["fixes/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_fix_serialise);

// The writer publish uses: the same bytes (tests/api/fix_json_writer_test.cpp), no JSON tree. The
// northing changes with every fix so that the doubles are not the same digits each time.
void BM_fix_json_writer(benchmark::State& state) {
  service::fix f = sample_fix();
  for (auto _ : state) {
    ++f.seq;
    f.position.northing += 0.000137;
    f.velocity[0] = static_cast<double>(f.seq % 1000) * 1.3e-4;
    std::string text = service::fix_json(f);
    benchmark::DoNotOptimize(text);
  }
  state.counters["fixes/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_fix_json_writer);

// The same changing fix through nlohmann::json, for a like-for-like comparison with the writer.
void BM_fix_serialise_varying(benchmark::State& state) {
  service::fix f = sample_fix();
  for (auto _ : state) {
    ++f.seq;
    f.position.northing += 0.000137;
    f.velocity[0] = static_cast<double>(f.seq % 1000) * 1.3e-4;
    std::string text = service::fix_to_json(f).dump();
    benchmark::DoNotOptimize(text);
  }
  state.counters["fixes/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_fix_serialise_varying);

// publish() on the publisher's thread (what the station strand pays), with N subscribers whose
// queues are drained outside the timed region.
void BM_hub_publish(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  boost::asio::io_context io;
  service::fix_hub hub({8192, 1u << 14});
  std::atomic<std::uint64_t> got{0};
  auto subs = subscribe(hub, io, n, got);
  io.poll();
  service::fix f = sample_fix();
  for (auto _ : state) {
    ++f.seq;
    hub.publish(f);
    if (f.seq % 4096 == 0) {
      state.PauseTiming();
      io.poll();
      state.ResumeTiming();
    }
  }
  hub.close();
  io.run();
  state.counters["fixes/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["dropped"] = static_cast<double>(hub.stats().dropped);
}
BENCHMARK(BM_hub_publish)->Arg(0)->Arg(1)->Arg(20);

// End to end: publish on this thread, N subscribers receive on another; timed until every
// subscriber has every fix (so the figure is bounded by the slower side).
void BM_hub_fanout_delivered(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  boost::asio::io_context io;
  service::fix_hub hub({8192, 1u << 15});
  std::atomic<std::uint64_t> got{0};
  auto subs = subscribe(hub, io, n, got);
  auto guard = boost::asio::make_work_guard(io);
  std::thread consumer([&io] { io.run(); });
  service::fix f = sample_fix();
  std::uint64_t published = 0;
  const auto wanted = [&] {
    return published * static_cast<std::uint64_t>(n);
  };
  for (auto _ : state) {
    ++f.seq;
    hub.publish(f);
    ++published;
    // Keep within the queues: never more than 8192 frames ahead of the subscribers.
    if (published % 1024 == 0) {
      while (got.load(std::memory_order_relaxed) + 8192u * static_cast<std::uint64_t>(n) < wanted())
        std::this_thread::yield();
    }
  }
  while (got.load() < wanted()) std::this_thread::yield();
  hub.close();
  guard.reset();
  consumer.join();
  state.counters["fixes/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["dropped"] = static_cast<double>(hub.stats().dropped);
}
BENCHMARK(BM_hub_fanout_delivered)->Arg(1)->Arg(20)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

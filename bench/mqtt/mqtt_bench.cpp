// mqtt_bench.cpp: gyrorts-mqtt-bench: N stations x R Hz of fixes through the service's MQTT
// publisher and a real Mosquitto to one subscriber: fixes/s and publish-to-receive latency.
//
// The publisher is the service's own (service::mqtt::publisher on an io_context thread, as the
// api's in `gyrorts serve`), fed with frames of the real fix_hub from a producer thread that
// spreads the stations' fixes evenly over each period. The subscriber is libmosquitto on its own
// thread (QoS 1), in the same process, so one steady clock times both ends: from the call of
// publish_fix() to the subscriber's message callback.
#include "service/hub/fix_hub.hpp"
#include "service/mqtt/publisher.hpp"
#include "tests/mqtt/broker.hpp"

#include <mosquitto.h>
#include <unistd.h>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/use_future.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace asio = boost::asio;
using steady = std::chrono::steady_clock;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(steady::now().time_since_epoch())
      .count();
}

struct run_state {
  int stations = 200;
  double rate_hz = 20;
  int warmup_s = 5;
  int window_s = 60;
  std::size_t per_station = 0;
  // published_at[station * per_station + seq - 1]: ns of the publish_fix() call; 0: not yet.
  std::vector<std::atomic<std::int64_t>> published_at;
  std::vector<std::atomic<std::uint8_t>> seen;
  std::int64_t window_start_ns = 0, window_end_ns = 0;
  std::mutex mutex;
  std::vector<double> latencies_ms;  // messages received inside the window
  std::atomic<std::uint64_t> received{0}, duplicates{0};
};

void on_message(struct mosquitto*, void* obj, const struct mosquitto_message* m) {
  const auto t = now_ns();
  auto* s = static_cast<run_state*>(obj);
  const std::string_view payload(static_cast<const char*>(m->payload),
                                 static_cast<std::size_t>(m->payloadlen));
  const auto j = nlohmann::json::parse(payload, nullptr, false);
  if (!j.is_object() || !j.contains("seq")) return;
  const std::string station = j["station"].get<std::string>();
  const int index = std::atoi(station.c_str() + 1);  // "s17"
  const auto seq = j["seq"].get<std::int64_t>();
  if (index < 0 || index >= s->stations || seq < 1 ||
      static_cast<std::size_t>(seq) > s->per_station)
    return;
  const std::size_t slot =
      static_cast<std::size_t>(index) * s->per_station + static_cast<std::size_t>(seq - 1);
  if (s->seen[slot].exchange(1) != 0) {
    ++s->duplicates;
    return;
  }
  ++s->received;
  const auto sent = s->published_at[slot].load();
  if (sent >= s->window_start_ns && sent < s->window_end_ns) {
    const std::lock_guard lock(s->mutex);
    s->latencies_ms.push_back(static_cast<double>(t - sent) * 1e-6);
  }
}

double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double cpu_seconds(pid_t pid) {
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (!f) return 0;
  char buf[1024] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  std::string text(buf, n);
  const auto close = text.rfind(')');
  std::istringstream in(text.substr(close + 2));
  std::string field;
  std::vector<std::string> fields;
  while (in >> field) fields.push_back(field);
  if (fields.size() < 13) return 0;
  return static_cast<double>(std::stoll(fields[11]) + std::stoll(fields[12])) /
         static_cast<double>(sysconf(_SC_CLK_TCK));
}

}  // namespace

int main(int argc, char** argv) {
  run_state s;
  int qos = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const int v = std::atoi(argv[i + 1]);
    if (a == "--stations")
      s.stations = v;
    else if (a == "--rate")
      s.rate_hz = v;
    else if (a == "--seconds")
      s.window_s = v;
    else if (a == "--warmup")
      s.warmup_s = v;
    else if (a == "--qos")
      qos = v;
    else {
      std::fprintf(stderr,
                   "usage: gyrorts-mqtt-bench [--stations 200] [--rate 20] [--seconds 60] "
                   "[--warmup 5] [--qos 1]\n");
      return 2;
    }
  }
  const double total_s = s.warmup_s + s.window_s + 1;
  s.per_station = static_cast<std::size_t>(total_s * s.rate_hz) + 2;
  const std::size_t slots = static_cast<std::size_t>(s.stations) * s.per_station;
  s.published_at = std::vector<std::atomic<std::int64_t>>(slots);
  s.seen = std::vector<std::atomic<std::uint8_t>>(slots);

  const auto dir =
      std::filesystem::temp_directory_path() / ("gyrorts-mqtt-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  gyrorts::mqtt_test::broker broker(dir);

  // The subscriber: libmosquitto with its own thread (a client, not the service).
  mosquitto_lib_init();
  struct mosquitto* sub = mosquitto_new("gyrorts-bench-sub", true, &s);
  mosquitto_message_callback_set(sub, on_message);
  if (mosquitto_connect(sub, "127.0.0.1", broker.port, 30) != MOSQ_ERR_SUCCESS ||
      mosquitto_subscribe(sub, nullptr, "gyrorts-bench/site/+/fix", qos) != MOSQ_ERR_SUCCESS ||
      mosquitto_loop_start(sub) != MOSQ_ERR_SUCCESS) {
    std::fprintf(stderr, "gyrorts-mqtt-bench: subscriber failed\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the SUBACK

  gyrorts::service::mqtt::publisher_options o;
  o.connection.broker = {"127.0.0.1", broker.port, false};
  o.connection.client_id = "gyrorts-bench";
  o.topic_prefix = "gyrorts-bench";
  o.site = "site";
  o.qos = qos;
  for (int i = 0; i < s.stations; ++i) o.stations.push_back("s" + std::to_string(i));
  o.log = [](const std::string& line) {
    std::fprintf(stderr, "%s\n", line.c_str());
  };
  asio::io_context io;
  auto work = asio::make_work_guard(io);
  gyrorts::service::mqtt::publisher pub(io.get_executor(), o);
  std::thread io_thread([&] { io.run(); });
  pub.start();
  gyrorts::service::fix_hub hub;
  while (!pub.stats().connected) std::this_thread::sleep_for(std::chrono::milliseconds(10));

  // The producer: station k's fix n at t0 + (n + k / stations) / rate.
  const auto period = std::chrono::duration<double>(1.0 / s.rate_hz);
  const auto step = period / s.stations;
  const auto t0 = steady::now() + std::chrono::milliseconds(100);
  s.window_start_ns = now_ns() + static_cast<std::int64_t>(s.warmup_s * 1e9) + 100'000'000;
  s.window_end_ns = s.window_start_ns + static_cast<std::int64_t>(s.window_s * 1e9);
  const double cpu0 = cpu_seconds(::getpid());
  std::uint64_t offered = 0, offered_in_window = 0;
  const std::size_t fixes_per_station = static_cast<std::size_t>(total_s * s.rate_hz) - 1;
  for (std::size_t n = 0; n < fixes_per_station; ++n) {
    for (int k = 0; k < s.stations; ++k) {
      const auto at = t0 + std::chrono::duration_cast<steady::duration>(
                               period * static_cast<double>(n) + step * k);
      std::this_thread::sleep_until(at);
      gyrorts::service::fix f;
      f.station = o.stations[static_cast<std::size_t>(k)];
      f.target = "shearer";
      f.seq = static_cast<std::int64_t>(n + 1);
      f.measured_at = gyrorts::service::clock::now();
      f.received_at = f.measured_at;
      const auto frame = hub.publish(f);
      const auto t = now_ns();
      s.published_at[static_cast<std::size_t>(k) * s.per_station + n].store(t);
      pub.publish_fix(frame);
      ++offered;
      if (t >= s.window_start_ns && t < s.window_end_ns) ++offered_in_window;
    }
  }
  const double cpu1 = cpu_seconds(::getpid());
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the last deliveries
  const auto st = pub.stats();
  asio::co_spawn(io, pub.shutdown(std::chrono::seconds(3)), asio::use_future).get();
  work.reset();
  io.stop();
  io_thread.join();
  mosquitto_loop_stop(sub, true);
  mosquitto_destroy(sub);

  std::vector<double> lat;
  {
    const std::lock_guard lock(s.mutex);
    lat = s.latencies_ms;
  }
  const std::size_t in_window = lat.size();
  const double p50 = percentile(lat, 0.50), p90 = percentile(lat, 0.90),
               p99 = percentile(lat, 0.99), max = percentile(lat, 1.0);
  const auto missing = offered - s.received.load();
  std::printf(
      "gyrorts-mqtt-bench: %d stations x %.0f Hz, QoS %d, %d s window after %d s warm-up\n"
      "  offered %.0f fixes/s, received %.0f fixes/s (window); %llu offered, %llu received, "
      "%llu missing, %llu duplicates, %llu dropped by the outbox\n"
      "  publish-to-receive ms: p50 %.3f  p90 %.3f  p99 %.3f  max %.3f  (%zu fixes)\n"
      "  CPU of this process (publisher + producer + subscriber): %.0f %% of one core\n",
      s.stations, s.rate_hz, qos, s.window_s, s.warmup_s,
      static_cast<double>(offered_in_window) / s.window_s,
      static_cast<double>(in_window) / s.window_s, static_cast<unsigned long long>(offered),
      static_cast<unsigned long long>(s.received.load()), static_cast<unsigned long long>(missing),
      static_cast<unsigned long long>(s.duplicates.load()),
      static_cast<unsigned long long>(st.dropped), p50, p90, p99, max, in_window,
      100.0 * (cpu1 - cpu0) / (total_s - 1));
  std::filesystem::remove_all(dir);
  return missing == 0 ? 0 : 1;
}

// metrics.cpp: renders the hub's, the service's and the server's figures as Prometheus text.
#include "api/metrics.hpp"

#include <cstdio>
#include <sstream>

namespace gyrorts::api {
namespace {

std::string number(double value) {
  std::array<char, 32> buf{};
  const int n = std::snprintf(buf.data(), buf.size(), "%.17g", value);
  return std::string(buf.data(), n > 0 ? static_cast<std::size_t>(n) : 0);
}

void header(std::ostringstream& out, const char* name, const char* type, const char* help) {
  out << "# HELP " << name << ' ' << help << "\n# TYPE " << name << ' ' << type << '\n';
}

}  // namespace

std::string escape_label(std::string_view value) {
  std::string out;
  out.reserve(value.size());
  for (const char c : value) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '"') {
      out += "\\\"";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string render_metrics(const service::hub_stats& hub, const health_view& health,
                           const api_counters& counters, const std::string& extra,
                           const std::optional<service::mqtt::mqtt_stats>& mqtt) {
  std::ostringstream out;
  header(out, "gyrorts_fixes_total", "counter", "Fixes published, per station.");
  for (const auto& s : hub.stations)
    out << "gyrorts_fixes_total{station=\"" << escape_label(s.station) << "\"} " << s.fixes << '\n';

  header(out, "gyrorts_fix_rate_hz", "gauge", "Fixes per second over the last 10 s, per station.");
  for (const auto& s : hub.stations)
    out << "gyrorts_fix_rate_hz{station=\"" << escape_label(s.station) << "\"} "
        << number(s.fix_rate_hz) << '\n';

  header(out, "gyrorts_fix_last_seq", "gauge", "Sequence number of the last fix, per station.");
  for (const auto& s : hub.stations)
    out << "gyrorts_fix_last_seq{station=\"" << escape_label(s.station) << "\"} " << s.last_seq
        << '\n';

  header(out, "gyrorts_fix_latency_seconds", "histogram",
         "From a fix's measurement epoch to its publication.");
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < service::latency_buckets.size(); ++i) {
    cumulative += hub.latency_counts[i];
    out << "gyrorts_fix_latency_seconds_bucket{le=\"" << number(service::latency_buckets[i])
        << "\"} " << cumulative << '\n';
  }
  cumulative += hub.latency_counts.back();
  out << "gyrorts_fix_latency_seconds_bucket{le=\"+Inf\"} " << cumulative << '\n';
  out << "gyrorts_fix_latency_seconds_sum " << number(hub.latency_sum) << '\n';
  out << "gyrorts_fix_latency_seconds_count " << cumulative << '\n';

  header(out, "gyrorts_station_events_total", "counter", "Station events published.");
  out << "gyrorts_station_events_total " << hub.events << '\n';

  header(out, "gyrorts_station_state", "gauge", "1 for the state each station is in.");
  for (const auto& s : health.stations)
    out << "gyrorts_station_state{station=\"" << escape_label(s.id) << "\",state=\""
        << escape_label(s.state) << "\"} 1\n";

  header(out, "gyrorts_db_up", "gauge", "1 when the database answers.");
  out << "gyrorts_db_up " << (health.database_up ? 1 : 0) << '\n';
  header(out, "gyrorts_db_queue_depth", "gauge", "Fixes waiting to be written to the database.");
  out << "gyrorts_db_queue_depth " << health.db_queue_depth << '\n';

  header(out, "gyrorts_websocket_clients", "gauge", "Stream clients connected now.");
  out << "gyrorts_websocket_clients " << counters.websocket_clients.load() << '\n';
  header(out, "gyrorts_websocket_dropped_total", "counter",
         "Stream clients dropped for being too slow.");
  out << "gyrorts_websocket_dropped_total " << hub.dropped << '\n';
  header(out, "gyrorts_websocket_frames_sent_total", "counter", "Stream messages sent.");
  out << "gyrorts_websocket_frames_sent_total " << counters.websocket_frames_sent.load() << '\n';
  header(out, "gyrorts_websocket_replayed_total", "counter", "Fixes sent by `since` replays.");
  out << "gyrorts_websocket_replayed_total " << counters.replayed_frames.load() << '\n';

  header(out, "gyrorts_stream_internal_latency_seconds", "histogram",
         "From an instrument reply's last byte in to its live WebSocket frame out, per client.");
  std::uint64_t frames = 0;
  for (std::size_t i = 0; i < stream_latency_buckets.size(); ++i) {
    frames += counters.stream_latency_counts[i].load(std::memory_order_relaxed);
    out << "gyrorts_stream_internal_latency_seconds_bucket{le=\""
        << number(stream_latency_buckets[i]) << "\"} " << frames << '\n';
  }
  frames += counters.stream_latency_counts.back().load(std::memory_order_relaxed);
  out << "gyrorts_stream_internal_latency_seconds_bucket{le=\"+Inf\"} " << frames << '\n';
  out << "gyrorts_stream_internal_latency_seconds_sum "
      << number(static_cast<double>(counters.stream_latency_sum_ns.load()) * 1e-9) << '\n';
  out << "gyrorts_stream_internal_latency_seconds_count " << frames << '\n';

  header(out, "gyrorts_http_connections", "gauge", "HTTP connections open now.");
  out << "gyrorts_http_connections " << counters.connections_open.load() << '\n';
  header(out, "gyrorts_http_connections_refused_total", "counter",
         "Connections refused over the connection limit.");
  out << "gyrorts_http_connections_refused_total " << counters.connections_refused.load() << '\n';
  header(out, "gyrorts_http_responses_total", "counter", "HTTP responses by status class.");
  for (unsigned cls = 1; cls <= 5; ++cls)
    out << "gyrorts_http_responses_total{code=\"" << cls << "xx\"} "
        << counters.responses[cls].load() << '\n';

  if (mqtt) {
    header(out, "gyrorts_mqtt_connected", "gauge", "1 while the MQTT broker connection is up.");
    out << "gyrorts_mqtt_connected " << (mqtt->connected ? 1 : 0) << '\n';
    header(out, "gyrorts_mqtt_published_total", "counter",
           "MQTT messages delivered: acknowledged by the broker (QoS 1) or written (QoS 0).");
    out << "gyrorts_mqtt_published_total " << mqtt->published << '\n';
    header(out, "gyrorts_mqtt_dropped_total", "counter",
           "MQTT messages dropped: the oldest of a full outbox, or QoS 0 lost with a connection.");
    out << "gyrorts_mqtt_dropped_total " << mqtt->dropped << '\n';
    header(out, "gyrorts_mqtt_outbox_depth", "gauge", "MQTT messages waiting in the outbox.");
    out << "gyrorts_mqtt_outbox_depth " << mqtt->queued << '\n';
    header(out, "gyrorts_mqtt_in_flight", "gauge",
           "MQTT messages handed to the client and not yet delivered.");
    out << "gyrorts_mqtt_in_flight " << mqtt->in_flight << '\n';
    header(out, "gyrorts_mqtt_connections_total", "counter",
           "Connections the MQTT broker accepted, the first included.");
    out << "gyrorts_mqtt_connections_total " << mqtt->connections << '\n';
  }

  out << extra;
  if (!extra.empty() && extra.back() != '\n') out << '\n';
  return out.str();
}

}  // namespace gyrorts::api

// report.cpp: latency summaries for the JSON report and the table printed at the end of a run.
#include "tools/load/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace gyrorts::load {

namespace {

nlohmann::ordered_json ms(double micros) {
  return std::round(micros) / 1000.0;
}

std::string fmt(const nlohmann::ordered_json& v, const char* format = "%.3f") {
  if (v.is_null()) return "-";
  if (v.is_number_integer() || v.is_number_unsigned()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v.get<double>());
    return buf;
  }
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

const nlohmann::ordered_json& at(const nlohmann::ordered_json& j, const char* a, const char* b) {
  static const nlohmann::ordered_json none;
  if (!j.contains(a) || !j[a].contains(b)) return none;
  return j[a][b];
}

}  // namespace

nlohmann::ordered_json latency_json(const latency_histogram& h) {
  nlohmann::ordered_json j;
  j["count"] = h.count();
  j["p50"] = ms(h.percentile(0.50));
  j["p90"] = ms(h.percentile(0.90));
  j["p99"] = ms(h.percentile(0.99));
  j["p999"] = ms(h.percentile(0.999));
  j["max"] = ms(static_cast<double>(h.max()));
  j["mean"] = ms(h.mean());
  return j;
}

nlohmann::ordered_json bucket_latency_json(const cumulative_buckets& b) {
  nlohmann::ordered_json j;
  const std::uint64_t n = b.empty() ? 0 : b.back().second;
  j["count"] = n;
  if (n == 0) return j;
  j["p50"] = std::round(bucket_quantile(b, 0.50) * 1e6) / 1000.0;
  j["p90"] = std::round(bucket_quantile(b, 0.90) * 1e6) / 1000.0;
  j["p99"] = std::round(bucket_quantile(b, 0.99) * 1e6) / 1000.0;
  double max_bucket = 0.0;
  std::uint64_t below = 0;
  for (const auto& [bound, cumulative] : b) {
    if (cumulative > below) max_bucket = bound;
    below = cumulative;
  }
  j["max_bucket"] = std::isinf(max_bucket) ? nlohmann::ordered_json("+Inf")
                                           : nlohmann::ordered_json(max_bucket * 1000.0);
  return j;
}

std::string report_table(const nlohmann::ordered_json& r) {
  std::ostringstream out;
  const auto row = [&](const std::string& name, const std::string& value) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %-44s %s\n", name.c_str(), value.c_str());
    out << buf;
  };
  const auto& run = r["run"];
  out << "gyrorts-load: " << fmt(run["stations"]) << " station(s) at " << fmt(run["rate_hz"], "%g")
      << " Hz, " << fmt(run["clients"]) << " WebSocket client(s), " << fmt(run["window_s"], "%.1f")
      << " s measured\n";
  row("fixes/s published by the service", fmt(at(r, "throughput", "published_per_s"), "%.1f"));
  row("fixes/s received, all clients", fmt(at(r, "throughput", "received_per_s"), "%.1f"));
  row("fixes/s received, per client",
      fmt(at(r, "throughput", "received_per_client_per_s"), "%.1f"));
  row("fixes/s stored in PostgreSQL", fmt(at(r, "throughput", "stored_per_s"), "%.1f"));
  for (const char* key : {"end_to_end_ms", "service_internal_ms"}) {
    const auto& l = r["latency"][key];
    std::string v = "p50 " + fmt(l.value("p50", nlohmann::ordered_json())) + "  p90 " +
                    fmt(l.value("p90", nlohmann::ordered_json())) + "  p99 " +
                    fmt(l.value("p99", nlohmann::ordered_json()));
    if (l.contains("max")) v += "  max " + fmt(l["max"]);
    if (l.contains("max_bucket")) v += "  max <= " + fmt(l["max_bucket"]);
    row(std::string("latency ") + key, v);
  }
  row("service epoch error (|t - sim epoch|) p99 ms",
      fmt(at(r, "latency", "epoch_error_ms").value("p99", nlohmann::ordered_json())));
  row("fixes not matched to a sim epoch", fmt(at(r, "latency", "unmatched")));
  row("seq gaps (missing fixes), all clients", fmt(at(r, "drops", "seq_gaps")));
  row("out-of-order or repeated fixes", fmt(at(r, "drops", "out_of_order")));
  row("clients closed early", fmt(at(r, "drops", "clients_closed_early")));
  row("clients dropped by the service (metric)", fmt(at(r, "drops", "service_dropped_clients")));
  row("stored: seq gaps / stations checked",
      fmt(at(r, "store", "seq_gaps")) + " / " + fmt(at(r, "store", "stations")));
  row("service CPU, % of one core", fmt(at(r, "cpu", "service_percent_of_core"), "%.1f"));
  row("machine CPU busy, % of all cores", fmt(at(r, "cpu", "machine_busy_percent"), "%.1f"));
  row("load average (1 min) start / end", fmt(at(r, "cpu", "load_average_start"), "%.2f") + " / " +
                                              fmt(at(r, "cpu", "load_average_end"), "%.2f"));
  row("gyrorts-load CPU, % of one core", fmt(at(r, "cpu", "load_tool_percent_of_core"), "%.1f"));
  row("service RSS start / end / peak MiB", fmt(at(r, "memory", "rss_start_mib"), "%.1f") + " / " +
                                                fmt(at(r, "memory", "rss_end_mib"), "%.1f") +
                                                " / " +
                                                fmt(at(r, "memory", "peak_rss_mib"), "%.1f"));
  row("service RSS growth over the window, %", fmt(at(r, "memory", "rss_growth_percent"), "%.2f"));
  return out.str();
}

}  // namespace gyrorts::load

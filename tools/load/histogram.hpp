// histogram.hpp: a log-linear latency histogram (microseconds, 1/128 relative resolution) with
// percentiles, and percentiles interpolated from Prometheus cumulative buckets.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gyrorts::load {

class latency_histogram {
 public:
  latency_histogram();

  // A latency in microseconds; negative values count as 0 (and are counted in negatives()).
  void record(std::int64_t micros);
  void merge(const latency_histogram& other);

  std::uint64_t count() const { return count_; }
  std::uint64_t negatives() const { return negatives_; }
  std::int64_t max() const { return max_; }
  std::int64_t min() const { return count_ == 0 ? 0 : min_; }
  double mean() const { return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_); }
  // The smallest recorded value v with at least q of the samples <= v (bucket upper edge,
  // clamped to the maximum seen), microseconds; 0 when empty.
  double percentile(double q) const;

 private:
  static std::size_t index_of(std::uint64_t v);
  static std::uint64_t upper_edge(std::size_t index);

  std::vector<std::uint64_t> buckets_;
  std::uint64_t count_ = 0;
  std::uint64_t negatives_ = 0;
  std::int64_t max_ = 0;
  std::int64_t min_ = 0;
  double sum_ = 0.0;
};

// A Prometheus histogram read from /metrics text: (upper bound in seconds, cumulative count),
// +Inf as infinity. Empty when the metric is absent.
using cumulative_buckets = std::vector<std::pair<double, std::uint64_t>>;
cumulative_buckets parse_prometheus_histogram(const std::string& text, const std::string& name);
// later - earlier, bucket by bucket (both from the same metric).
cumulative_buckets subtract(const cumulative_buckets& later, const cumulative_buckets& earlier);
// The q-quantile by linear interpolation inside the bucket that holds it (seconds); the lower edge
// of the first bucket is 0. NaN when empty.
double bucket_quantile(const cumulative_buckets& buckets, double q);

}  // namespace gyrorts::load

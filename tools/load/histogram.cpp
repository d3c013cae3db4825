// histogram.cpp: the log-linear latency histogram and Prometheus bucket quantiles.
#include "tools/load/histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>

namespace gyrorts::load {

namespace {
constexpr unsigned sub_bits = 7;  // 128 sub-buckets per power of two
constexpr std::uint64_t sub_count = 1u << sub_bits;
constexpr std::size_t magnitudes = 40;  // up to 2^(40+7) us
}  // namespace

latency_histogram::latency_histogram() : buckets_((magnitudes + 1) * sub_count, 0) {}

std::size_t latency_histogram::index_of(std::uint64_t v) {
  if (v < sub_count) return static_cast<std::size_t>(v);
  const unsigned width = static_cast<unsigned>(std::bit_width(v));  // > sub_bits
  const unsigned shift = width - sub_bits;
  const std::size_t magnitude = std::min<std::size_t>(shift, magnitudes);
  const std::uint64_t sub = (v >> shift) - (sub_count >> 1);  // 0..63 within the top half
  return magnitude * sub_count + static_cast<std::size_t>(sub) * 2 + ((v >> (shift - 1)) & 1u);
}

std::uint64_t latency_histogram::upper_edge(std::size_t index) {
  if (index < sub_count) return index;
  const std::size_t magnitude = index / sub_count;
  const std::uint64_t within = index % sub_count;
  const unsigned shift = static_cast<unsigned>(magnitude) - 1;
  // Values v with v >> shift == (sub_count >> 1) * 2 + within, i.e. [base, base + 2^shift).
  const std::uint64_t base = (sub_count + within) << shift;
  return base + (std::uint64_t{1} << shift) - 1;
}

void latency_histogram::record(std::int64_t micros) {
  if (micros < 0) {
    ++negatives_;
    micros = 0;
  }
  const auto v = static_cast<std::uint64_t>(micros);
  ++buckets_[std::min(index_of(v), buckets_.size() - 1)];
  if (count_ == 0 || micros < min_) min_ = micros;
  if (count_ == 0 || micros > max_) max_ = micros;
  ++count_;
  sum_ += static_cast<double>(micros);
}

void latency_histogram::merge(const latency_histogram& other) {
  if (other.count_ == 0) return;
  for (std::size_t i = 0; i < buckets_.size(); ++i) buckets_[i] += other.buckets_[i];
  if (count_ == 0 || other.min_ < min_) min_ = other.min_;
  if (count_ == 0 || other.max_ > max_) max_ = other.max_;
  count_ += other.count_;
  negatives_ += other.negatives_;
  sum_ += other.sum_;
}

double latency_histogram::percentile(double q) const {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < buckets_.size(); ++i) {
    seen += buckets_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1))
      return static_cast<double>(
          std::min<std::uint64_t>(upper_edge(i), static_cast<std::uint64_t>(max_)));
  }
  return static_cast<double>(max_);
}

cumulative_buckets parse_prometheus_histogram(const std::string& text, const std::string& name) {
  cumulative_buckets out;
  const std::string prefix = name + "_bucket{le=\"";
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    const auto close = line.find('"', prefix.size());
    if (close == std::string::npos) continue;
    const std::string le = line.substr(prefix.size(), close - prefix.size());
    const auto space = line.find(' ', close);
    if (space == std::string::npos) continue;
    const double bound = le == "+Inf" ? std::numeric_limits<double>::infinity() : std::stod(le);
    out.emplace_back(bound, std::stoull(line.substr(space + 1)));
  }
  return out;
}

cumulative_buckets subtract(const cumulative_buckets& later, const cumulative_buckets& earlier) {
  cumulative_buckets out = later;
  for (std::size_t i = 0; i < out.size() && i < earlier.size(); ++i)
    out[i].second = later[i].second >= earlier[i].second ? later[i].second - earlier[i].second : 0;
  return out;
}

double bucket_quantile(const cumulative_buckets& buckets, double q) {
  if (buckets.empty() || buckets.back().second == 0)
    return std::numeric_limits<double>::quiet_NaN();
  const double rank = q * static_cast<double>(buckets.back().second);
  double lower = 0.0;
  std::uint64_t below = 0;
  for (const auto& [bound, cumulative] : buckets) {
    if (static_cast<double>(cumulative) >= rank && cumulative > below) {
      if (std::isinf(bound)) return lower;  // beyond the last finite bound: report that bound
      const double fraction =
          (rank - static_cast<double>(below)) / static_cast<double>(cumulative - below);
      return lower + (bound - lower) * std::clamp(fraction, 0.0, 1.0);
    }
    lower = std::isinf(bound) ? lower : bound;
    below = cumulative;
  }
  return lower;
}

}  // namespace gyrorts::load

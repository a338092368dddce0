#include "wmr/metrics/latency_histogram.hpp"

#include <algorithm>
#include <bit>

#include "wmr/metrics/percentile.hpp"

namespace wmr::metrics {

namespace {
constexpr std::uint64_t kSub = std::uint64_t{1} << LatencyHistogram::kSubBits;
}  // namespace

std::size_t LatencyHistogram::BucketOf(std::int64_t ns) noexcept {
  const std::uint64_t v = ns < 0 ? 0 : static_cast<std::uint64_t>(ns);
  if (v < kSub) return static_cast<std::size_t>(v);
  const int e = std::bit_width(v) - 1;  // 2^e <= v < 2^(e+1), e >= kSubBits
  if (e >= kTopExponent) return kBuckets - 1;
  const std::uint64_t sub = (v >> (e - kSubBits)) - kSub;  // 0 .. kSub - 1
  return static_cast<std::size_t>(kSub * static_cast<std::uint64_t>(e - kSubBits + 1) + sub);
}

std::int64_t LatencyHistogram::LowerBound(std::size_t bucket) noexcept {
  if (bucket < kSub) return static_cast<std::int64_t>(bucket);
  const std::uint64_t block = bucket / kSub;  // 1 .. : e = block + kSubBits - 1
  const std::uint64_t sub = bucket % kSub;
  const int shift = static_cast<int>(block) - 1;
  return static_cast<std::int64_t>((kSub + sub) << shift);
}

void LatencyHistogram::Add(std::int64_t ns) noexcept {
  ns = std::max<std::int64_t>(ns, 0);
  ++counts_[BucketOf(ns)];
  if (count_ == 0 || ns < min_) min_ = ns;
  if (count_ == 0 || ns > max_) max_ = ns;
  ++count_;
}

std::int64_t LatencyHistogram::Percentile(double p) const noexcept {
  if (count_ == 0) return 0;
  const std::size_t rank = NearestRankIndex(static_cast<std::size_t>(count_), p);  // 0-based
  if (rank == 0) return min_;
  if (rank + 1 >= count_) return max_;
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBuckets; ++b) {
    seen += counts_[b];
    if (seen > rank) return std::clamp(LowerBound(b), min_, max_);
  }
  return max_;
}

nlohmann::json LatencyPercentilesUs(const LatencyHistogram& h) {
  if (h.count() == 0) return nullptr;
  const auto us = [&h](double p) { return static_cast<double>(h.Percentile(p)) / 1e3; };
  return {{"samples", h.count()}, {"p50", us(0.5)}, {"p90", us(0.9)},
          {"p99", us(0.99)},      {"max", us(1.0)}, {"min", us(0.0)}};
}

}  // namespace wmr::metrics

#pragma once
// Latencies of a run of any length in fixed memory (35 KiB): nanosecond samples counted in
// log-linear buckets, so a process that measures every cycle of a day-long run neither grows nor
// allocates in its loop (a vector of every sample grew by 2.9 MB an hour at 100 Hz, and a
// reserved one stopped counting once full).
//
// Buckets: exact below 2^kSubBits ns; above, each power of two [2^e, 2^(e+1)) is cut into
// 2^kSubBits buckets of width 2^(e - kSubBits), so a bucket is narrower than 1/128 of its lower
// bound; values from 2^kTopExponent ns (about 18 minutes) share the top bucket. A percentile is
// metrics::NearestRank's rank (percentile.hpp) taken over the buckets: the lower bound of the
// bucket holding that sample, at most 0.8 % below it, never above; min and max are exact. Pure.

#include <array>
#include <cstddef>
#include <cstdint>

#include <nlohmann/json.hpp>

namespace wmr::metrics {

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 7;
  static constexpr int kTopExponent = 40;
  static constexpr std::size_t kBuckets =
      (std::size_t{1} << kSubBits) * static_cast<std::size_t>(kTopExponent - kSubBits + 1);

  /// Counts one sample; a negative one (clocks of two hosts) is counted as 0.
  void Add(std::int64_t ns) noexcept;
  std::uint64_t count() const noexcept { return count_; }
  std::int64_t min() const noexcept { return min_; }  ///< 0 when empty
  std::int64_t max() const noexcept { return max_; }  ///< 0 when empty
  /// The nearest-rank p-th percentile (p in [0, 1], clamped) as described above; p = 0 is the
  /// exact minimum, p = 1 the exact maximum. 0 when empty.
  std::int64_t Percentile(double p) const noexcept;

  /// The bucket of a value >= 0, and the lower bound of a bucket (for tests and the docs).
  static std::size_t BucketOf(std::int64_t ns) noexcept;
  static std::int64_t LowerBound(std::size_t bucket) noexcept;

 private:
  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t count_{0};
  std::int64_t min_{0};
  std::int64_t max_{0};
};

/// {samples, min, p50, p90, p99, max} in microseconds, as LatencyPercentilesUs of a vector
/// (percentile.hpp) but from the histogram; null for no samples.
nlohmann::json LatencyPercentilesUs(const LatencyHistogram& h);

}  // namespace wmr::metrics

#pragma once
// The project's one percentile definition: nearest rank. The p-th percentile of n samples is
// the smallest sample with at least p·n of the samples at or below it, so every figure reported
// is a measured sample, never an interpolation. p = 0 gives the minimum, p = 1 the maximum.
// Pure; allocation only where a function returns a container.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace wmr::metrics {

/// Index into n ascending samples (n > 0) of the nearest-rank p-th percentile, p in [0, 1]
/// (clamped): ceil(p·n) - 1, at least 0.
std::size_t NearestRankIndex(std::size_t n, double p);

/// The nearest-rank p-th percentile of `sorted` (ascending, non-empty).
template <typename T>
T NearestRank(const std::vector<T>& sorted, double p) {
  return sorted[NearestRankIndex(sorted.size(), p)];
}

/// {samples, min, p50, p90, p99, max} in microseconds of nanosecond samples in any order (the
/// latency fields of the processes' stats files); null for no samples.
nlohmann::json LatencyPercentilesUs(std::vector<std::int64_t> ns);

}  // namespace wmr::metrics

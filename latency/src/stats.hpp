#pragma once

// Round-trip statistics of one run: pure functions over a vector of round-trip times.
// Percentiles are nearest-rank (the smallest sample with at least p of the samples at or below
// it), so every reported figure is a measured round trip, never an interpolation.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace wmr::latency {

struct RttSummary {
  std::size_t samples = 0;
  double min_us = 0;
  double p50_us = 0;
  double p90_us = 0;
  double p99_us = 0;
  double p999_us = 0;
  double max_us = 0;
  double mean_us = 0;
  double stddev_us = 0;  // sample standard deviation (n - 1); 0 for fewer than two samples
};

// Nearest-rank percentile of `sorted` (ascending, non-empty), p in [0, 1].
double NearestRank(const std::vector<double>& sorted, double p);

// Summary of the round trips in nanoseconds (any order). All zero for an empty vector.
RttSummary Summarize(const std::vector<std::int64_t>& rtt_ns);

// The same summary with every time halved: the one-way estimate RTT / 2.
RttSummary Halve(const RttSummary& rtt);

nlohmann::json ToJson(const RttSummary& s);

}  // namespace wmr::latency

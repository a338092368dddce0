#pragma once

// Round-trip statistics of one run: pure functions over a vector of round-trip times.
// Percentiles are nearest-rank (the smallest sample with at least p of the samples at or below
// it), so every reported figure is a measured round trip, never an interpolation.

#include <cstddef>
#include <cstdint>
#include <string>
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

// One statistics line of Cyclone DDS's `ddsperf ping` (cyclonedds-tools 0.10): every second it
// prints, per pong peer, "... size S mean M min A 50% B 90% C 99% D max E cnt N" in us over that
// second's round trips. Each value is (receive time - the ping's source timestamp) / 2 (ddsperf's
// process_pong), i.e. HALF the round trip; percentiles are ddsperf's own (sorted raw samples).
struct DdsperfWindow {
  double t_s = 0;  // seconds since ddsperf started, the line's "[pid] T" stamp
  std::uint32_t size_bytes = 0;
  double mean_us = 0;  // all as printed: one way = RTT / 2
  double min_us = 0;
  double p50_us = 0;
  double p90_us = 0;
  double p99_us = 0;
  double max_us = 0;
  std::uint64_t count = 0;
};
// Every such line of `text` (other lines ignored).
std::vector<DdsperfWindow> ParseDdsperfPing(const std::string& text);

}  // namespace wmr::latency

#include "stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wmr::latency {

double NearestRank(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("NearestRank: no samples");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("NearestRank: p outside [0, 1]");
  const auto n = static_cast<double>(sorted.size());
  // rank = ceil(p n), 1-based; p = 0 is the minimum.
  auto rank = static_cast<std::size_t>(std::ceil(p * n - 1e-9));
  rank = std::clamp<std::size_t>(rank, 1, sorted.size());
  return sorted[rank - 1];
}

RttSummary Summarize(const std::vector<std::int64_t>& rtt_ns) {
  RttSummary s;
  if (rtt_ns.empty()) return s;
  std::vector<double> us;
  us.reserve(rtt_ns.size());
  for (const std::int64_t v : rtt_ns) us.push_back(static_cast<double>(v) / 1e3);
  std::sort(us.begin(), us.end());
  s.samples = us.size();
  s.min_us = us.front();
  s.max_us = us.back();
  s.p50_us = NearestRank(us, 0.50);
  s.p90_us = NearestRank(us, 0.90);
  s.p99_us = NearestRank(us, 0.99);
  s.p999_us = NearestRank(us, 0.999);
  double sum = 0;
  for (const double v : us) sum += v;
  s.mean_us = sum / static_cast<double>(us.size());
  if (us.size() > 1) {
    double sq = 0;
    for (const double v : us) sq += (v - s.mean_us) * (v - s.mean_us);
    s.stddev_us = std::sqrt(sq / static_cast<double>(us.size() - 1));
  }
  return s;
}

RttSummary Halve(const RttSummary& rtt) {
  RttSummary s = rtt;
  for (double* v : {&s.min_us, &s.p50_us, &s.p90_us, &s.p99_us, &s.p999_us, &s.max_us, &s.mean_us,
                    &s.stddev_us}) {
    *v /= 2.0;
  }
  return s;
}

nlohmann::json ToJson(const RttSummary& s) {
  return {{"samples", s.samples}, {"min", s.min_us},   {"p50", s.p50_us},
          {"p90", s.p90_us},      {"p99", s.p99_us},   {"p99_9", s.p999_us},
          {"max", s.max_us},      {"mean", s.mean_us}, {"stddev", s.stddev_us}};
}

}  // namespace wmr::latency

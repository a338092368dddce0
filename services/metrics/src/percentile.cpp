#include "wmr/metrics/percentile.hpp"

#include <algorithm>
#include <cmath>

namespace wmr::metrics {

std::size_t NearestRankIndex(std::size_t n, double p) {
  const double clamped = std::clamp(p, 0.0, 1.0);
  // ceil(p n) computed with a tolerance, so 0.99 * 100 (99.00000000000001) is rank 99, not 100.
  const auto rank = static_cast<std::size_t>(std::ceil(clamped * static_cast<double>(n) - 1e-9));
  return std::clamp<std::size_t>(rank, 1, n) - 1;
}

nlohmann::json LatencyPercentilesUs(std::vector<std::int64_t> ns) {
  if (ns.empty()) return nullptr;
  std::sort(ns.begin(), ns.end());
  auto us = [&ns](double p) { return static_cast<double>(NearestRank(ns, p)) / 1e3; };
  return {{"samples", ns.size()}, {"p50", us(0.5)}, {"p90", us(0.9)},
          {"p99", us(0.99)},      {"max", us(1.0)}, {"min", us(0.0)}};
}

}  // namespace wmr::metrics

#include "stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

namespace wmr::latency {
namespace {

TEST(StatsTest, NearestRankPicksMeasuredSamples) {
  const std::vector<double> v{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(NearestRank(v, 0.0), 1);
  EXPECT_EQ(NearestRank(v, 0.5), 5);  // ceil(5) = 5th
  EXPECT_EQ(NearestRank(v, 0.9), 9);
  EXPECT_EQ(NearestRank(v, 0.91), 10);  // ceil(9.1) = 10th
  EXPECT_EQ(NearestRank(v, 1.0), 10);
  EXPECT_THROW(NearestRank({}, 0.5), std::invalid_argument);
  EXPECT_THROW(NearestRank(v, 1.5), std::invalid_argument);
}

TEST(StatsTest, SummaryOfOneToThousandMicroseconds) {
  std::vector<std::int64_t> ns(1000);
  std::iota(ns.begin(), ns.end(), 1);
  for (auto& v : ns) v *= 1000;  // 1..1000 us
  std::shuffle(ns.begin(), ns.end(), std::mt19937{42});
  const RttSummary s = Summarize(ns);
  EXPECT_EQ(s.samples, 1000u);
  EXPECT_DOUBLE_EQ(s.min_us, 1);
  EXPECT_DOUBLE_EQ(s.p50_us, 500);
  EXPECT_DOUBLE_EQ(s.p90_us, 900);
  EXPECT_DOUBLE_EQ(s.p99_us, 990);
  EXPECT_DOUBLE_EQ(s.p999_us, 999);
  EXPECT_DOUBLE_EQ(s.max_us, 1000);
  EXPECT_DOUBLE_EQ(s.mean_us, 500.5);
  // Sample standard deviation of 1..n: sqrt(n (n + 1) / 12).
  EXPECT_NEAR(s.stddev_us, std::sqrt(1000.0 * 1001.0 / 12.0), 1e-9);
  const RttSummary h = Halve(s);
  EXPECT_DOUBLE_EQ(h.p50_us, 250);
  EXPECT_DOUBLE_EQ(h.max_us, 500);
  EXPECT_EQ(h.samples, 1000u);
}

TEST(StatsTest, OrderedAndEmpty) {
  std::mt19937 rng{7};
  std::lognormal_distribution<double> dist(4.0, 0.8);
  std::vector<std::int64_t> ns(5000);
  for (auto& v : ns) v = static_cast<std::int64_t>(dist(rng) * 1000);
  const RttSummary s = Summarize(ns);
  EXPECT_LE(s.min_us, s.p50_us);
  EXPECT_LE(s.p50_us, s.p90_us);
  EXPECT_LE(s.p90_us, s.p99_us);
  EXPECT_LE(s.p99_us, s.p999_us);
  EXPECT_LE(s.p999_us, s.max_us);
  const RttSummary e = Summarize({});
  EXPECT_EQ(e.samples, 0u);
  EXPECT_EQ(e.max_us, 0);
  EXPECT_EQ(ToJson(s).size(), 9u);
}

}  // namespace
}  // namespace wmr::latency

#include "stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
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

TEST(StatsTest, ParsesDdsperfPingLines) {
  // Lines as cyclonedds-tools 0.10.2's `ddsperf ping` printed them on the development VM.
  const std::string text =
      "[31815] participant vm:31815: new (self)\n"
      "[31815] 2.000  vm:31814 size 12 mean 22.901us min 13.520us 50% 20.067us 90% 27.817us "
      "99% 73.654us max 1381.298us cnt 21672\n"
      "[31815] 2.000  rss:7.7MB vcsw:20660 ivcsw:1122 recvUC:12%+37%\n"
      "[31815] 3.000  vm:31814 size 12 mean 23.025us min 13.936us 50% 20.192us 90% 23.599us "
      "99% 68.900us max 2387.370us cnt 21591\n"
      "[31815] 4.000  vm:31814 size 12 mean 23.0us min 13.9us 50% 20.1us\n";  // cut off
  const auto w = ParseDdsperfPing(text);
  ASSERT_EQ(w.size(), 2U);
  EXPECT_DOUBLE_EQ(w[0].t_s, 2.0);
  EXPECT_EQ(w[0].size_bytes, 12U);
  EXPECT_DOUBLE_EQ(w[0].mean_us, 22.901);
  EXPECT_DOUBLE_EQ(w[0].min_us, 13.520);
  EXPECT_DOUBLE_EQ(w[0].p50_us, 20.067);
  EXPECT_DOUBLE_EQ(w[0].p90_us, 27.817);
  EXPECT_DOUBLE_EQ(w[0].p99_us, 73.654);
  EXPECT_DOUBLE_EQ(w[0].max_us, 1381.298);
  EXPECT_EQ(w[0].count, 21672U);
  EXPECT_EQ(w[1].count, 21591U);
  EXPECT_TRUE(ParseDdsperfPing("no such lines\n[1] x\n").empty());
}

}  // namespace
}  // namespace wmr::latency

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <vector>

#include "wmr/metrics/latency_histogram.hpp"
#include "wmr/metrics/percentile.hpp"
#include "wmr/metrics/samples.hpp"
#include "wmr/metrics/shortest_double.hpp"
#include "wmr/metrics/summary.hpp"

namespace wmr::metrics {
namespace {

// A synthetic run: errors decay as exp(-t), a joint at 10 s bumps e2 by 1 mm.
std::vector<SampleRow> Synthetic() {
  std::vector<SampleRow> rows;
  for (int k = 0; k <= 2000; ++k) {
    SampleRow r;
    r.t = 0.01 * k;
    r.e1 = 0.01 * std::exp(-r.t);
    r.e2 = 0.005 * std::exp(-r.t) + (std::abs(r.t - 10.5) < 0.2 ? 0.001 : 0.0);
    r.e3 = 0.0;
    r.v_weld = 0.0075 + (r.t > 5 ? 0.001 : 0.0);
    r.w_rw = k < 100 ? (k % 2 ? 1.0 : -1.0) : 0.3;
    r.w_lw = 0.3;
    r.tau_r = k == 7 ? -2.5 : 0.1;
    r.l = 0.2 + 1e-4 * std::sin(r.t);
    rows.push_back(r);
  }
  return rows;
}

TEST(Summary, ConvergenceAndStatistics) {
  SummaryOptions o;
  o.joint_times_s = {10.0};
  o.segment_kinds = {"line", "arc"};
  const Summary s = Summarize(Synthetic(), o);
  // |e1| < 0.5 mm once 0.01 exp(-t) < 5e-4: t > ln 20 = 2.9957.
  ASSERT_TRUE(s.convergence_time_s);
  EXPECT_NEAR(*s.convergence_time_s, 3.0, 0.0051);
  EXPECT_NEAR(s.max_abs_error_after_convergence->e2_mm, 1.0, 0.01);  // the joint bump
  EXPECT_EQ(s.sign_changes_right_first, 99);
  EXPECT_EQ(*s.sign_changes_right_after, 0);
  EXPECT_DOUBLE_EQ(s.peak_torque_right_nm, 2.5);
  ASSERT_EQ(s.joints.size(), 1u);
  EXPECT_NEAR(s.joints[0].max_abs_error.e2_mm, 1.0, 0.01);
  ASSERT_EQ(s.segments.size(), 2u);
  EXPECT_EQ(s.segments[1].kind, "arc");
  // v_weld is 1 mm/s high after 5 s, exact before: RMS over [3, 20] is sqrt(15/17) mm/s.
  EXPECT_NEAR(*s.welding_speed_rms_error_mm_s, std::sqrt(1500.0 / 1700.0), 0.01);
  const auto j = ToJson(s, o);
  EXPECT_TRUE(j["convergence_time_s"].is_number());
  EXPECT_EQ(j["wheel_sign_changes_first_5s"]["right"], 99);
}

TEST(Summary, NeverConvergedIsNull) {
  std::vector<SampleRow> rows = Synthetic();
  for (auto& r : rows) r.e3 = 0.1;
  const Summary s = Summarize(rows, {});
  EXPECT_FALSE(s.convergence_time_s);
  EXPECT_TRUE(ToJson(s, {})["convergence_time_s"].is_null());
}

TEST(Samples, CsvRoundTripIsExact) {
  const std::vector<SampleRow> rows = Synthetic();
  std::stringstream ss;
  WriteCsv(ss, rows);
  const std::vector<SampleRow> back = ReadCsv(ss);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(back[i].e1, rows[i].e1);
    ASSERT_EQ(back[i].l, rows[i].l);
  }
}

TEST(Samples, MalformedCsvIsAClearError) {
  std::stringstream bad_header("t,x\n1,2\n");
  EXPECT_THROW(ReadCsv(bad_header), std::runtime_error);
  std::stringstream short_row(CsvHeader() + "\n1,2,3\n");
  try {
    ReadCsv(short_row);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos);
  }
}

}  // namespace
}  // namespace wmr::metrics

namespace wmr::metrics {
namespace {

// Nearest rank by its definition: the smallest sample with at least p of the samples at or
// below it, counted by brute force here.
TEST(Percentile, NearestRankIsTheSmallestSampleCoveringP) {
  std::vector<int> v(100);
  for (int i = 0; i < 100; ++i) v[static_cast<std::size_t>(i)] = 10 * (i + 1);  // 10 .. 1000
  for (const double p : {0.0, 0.01, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    int want = v.back();
    for (const int x : v) {
      const auto at_or_below = std::count_if(v.begin(), v.end(), [x](int y) { return y <= x; });
      if (static_cast<double>(at_or_below) >= p * 100.0 - 1e-9) {
        want = x;
        break;
      }
    }
    EXPECT_EQ(NearestRank(v, p), want) << "p = " << p;
  }
  EXPECT_EQ(NearestRank(v, 0.5), 500);   // 50 of 100 at or below 500
  EXPECT_EQ(NearestRank(v, 0.99), 990);  // not 1000: 0.99 * 100 is 99 despite rounding
  EXPECT_EQ(NearestRank(std::vector<int>{7}, 0.5), 7);
  EXPECT_EQ(NearestRankIndex(3, -1.0), 0u);  // clamped
  EXPECT_EQ(NearestRankIndex(3, 2.0), 2u);
}

TEST(Percentile, LatencyJsonInMicrosecondsFromUnsortedNanoseconds) {
  EXPECT_TRUE(LatencyPercentilesUs(std::vector<std::int64_t>{}).is_null());
  const nlohmann::json j = LatencyPercentilesUs(std::vector<std::int64_t>{4000, 1000, 3000, 2000});
  EXPECT_EQ(j["samples"], 4);
  EXPECT_EQ(j["min"], 1.0);
  EXPECT_EQ(j["p50"], 2.0);  // 2 of 4 at or below 2 us
  EXPECT_EQ(j["p90"], 4.0);
  EXPECT_EQ(j["max"], 4.0);
}

TEST(LatencyHistogram, BucketsAreContiguousAndNarrow) {
  // Every value maps to the bucket whose lower bound is at or below it, the next bucket's above
  // it; widths under 1/128 of the bound above 128 ns, exact below.
  for (std::int64_t v : {0L, 1L, 127L, 128L, 129L, 255L, 256L, 257L, 1000L, 4095L, 4096L, 999'999L,
                         10'000'000L, (1L << 39) + 12345L}) {
    const std::size_t b = LatencyHistogram::BucketOf(v);
    EXPECT_LE(LatencyHistogram::LowerBound(b), v) << v;
    EXPECT_GT(LatencyHistogram::LowerBound(b + 1), v) << v;
    if (v < 128) {
      EXPECT_EQ(LatencyHistogram::LowerBound(b), v);
    }
    EXPECT_LE(LatencyHistogram::LowerBound(b + 1) - LatencyHistogram::LowerBound(b),
              std::max<std::int64_t>(1, LatencyHistogram::LowerBound(b) / 128))
        << v;
  }
  for (std::size_t b = 0; b + 1 < LatencyHistogram::kBuckets; ++b) {
    ASSERT_LT(LatencyHistogram::LowerBound(b), LatencyHistogram::LowerBound(b + 1)) << b;
    ASSERT_EQ(LatencyHistogram::BucketOf(LatencyHistogram::LowerBound(b)), b) << b;
  }
  EXPECT_EQ(LatencyHistogram::BucketOf(std::int64_t{1} << 50), LatencyHistogram::kBuckets - 1);
  EXPECT_EQ(LatencyHistogram::BucketOf(-5), 0u);
}

TEST(LatencyHistogram, PercentilesWithinABucketBelowTheNearestRank) {
  // Against the exact nearest rank of the same samples: never above it, at most 1/128 below.
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> d(std::log(80'000.0), 0.6);  // ~80 us, a long tail
  std::vector<std::int64_t> v;
  LatencyHistogram h;
  for (int i = 0; i < 20'000; ++i) {
    const auto ns = static_cast<std::int64_t>(d(rng));
    v.push_back(ns);
    h.Add(ns);
  }
  std::sort(v.begin(), v.end());
  EXPECT_EQ(h.count(), v.size());
  EXPECT_EQ(h.min(), v.front());
  EXPECT_EQ(h.max(), v.back());
  for (double p : {0.0, 0.01, 0.1, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    const std::int64_t exact = NearestRank(v, p);
    EXPECT_LE(h.Percentile(p), exact) << p;
    EXPECT_GE(h.Percentile(p), exact - exact / 128 - 1) << p;
  }
  EXPECT_EQ(h.Percentile(0.0), v.front());
  EXPECT_EQ(h.Percentile(1.0), v.back());
}

TEST(LatencyHistogram, JsonAsTheVectorFormAndEmptyIsNull) {
  LatencyHistogram h;
  EXPECT_TRUE(LatencyPercentilesUs(h).is_null());
  EXPECT_EQ(h.Percentile(0.5), 0);
  // Multiples of each bucket's width are exact: the same figures as the vector form.
  for (std::int64_t ns : {4000, 1000, 3008, 2000}) h.Add(ns);
  const nlohmann::json a = LatencyPercentilesUs(h);
  const nlohmann::json b = LatencyPercentilesUs(std::vector<std::int64_t>{4000, 1000, 3008, 2000});
  EXPECT_EQ(a, b);
  h.Add(-3);  // counted as 0
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.count(), 5u);
  EXPECT_LE(sizeof(LatencyHistogram), 36u * 1024u);  // fixed, whatever the run's length
}

// FormatShortest against the library it replaces in samples.csv, character for character: any
// bit pattern (every branch, the library's own cases included), random doubles over the range of
// exact arithmetic and beyond it, the decimal fractions a run writes (k * 0.01 s), integers,
// and the neighbours of every power of ten near the fixed/scientific boundary.
TEST(ShortestDouble, SameCharactersAsStdToChars) {
  long mismatches = 0;
  long checked = 0;
  std::string first;
  const auto check = [&](double v) {
    char want[64];
    char got[64];
    char* want_end = std::to_chars(want, want + sizeof(want), v).ptr;
    char* got_end = FormatShortest(v, got);
    ++checked;
    if (std::string(+want, want_end) != std::string(+got, got_end)) {
      if (mismatches++ == 0)
        first = std::string(want, want_end) + " != " + std::string(got, got_end);
    }
  };
  std::mt19937_64 rng(15);
  for (int i = 0; i < 300000; ++i) check(std::bit_cast<double>(rng()));
  for (int i = 0; i < 300000; ++i) {
    const double mantissa = 1.0 + static_cast<double>(rng() >> 11) * 0x1p-53;
    const double v = std::ldexp(mantissa, static_cast<int>(rng() % 140) - 70);
    check(v);
    check(-v);
  }
  for (int k = 0; k < 200000; ++k) {
    check(k * 0.01);
    check(k * 1e-7);
    check(k / 7.0);
    check(static_cast<double>(k));
  }
  for (int e = -18; e <= 18; ++e) {
    for (const double toward : {0.0, 1e300}) {
      double v = std::pow(10.0, e);
      for (int n = 0; n < 40; ++n, v = std::nextafter(v, toward)) check(v);
    }
  }
  EXPECT_EQ(mismatches, 0) << "of " << checked << "; first: " << first;
  EXPECT_GT(checked, 1500000);
}

// A row as WriteCsvRow writes it: FormatCsvRow's bytes, header order, shortest round trips.
TEST(Samples, FormatCsvRowIsWriteCsvRow) {
  SampleRow r;
  r.t = 0.01;
  r.x = 0.32176380902050417;
  r.e2 = -1e-5;
  r.v_weld = 0.0075;
  char buf[kCsvRowMaxChars];
  const std::string row(buf, FormatCsvRow(r, buf));
  std::ostringstream out;
  WriteCsvRow(out, r);
  EXPECT_EQ(row, out.str());
  EXPECT_EQ(row, "0.01,0.32176380902050417,0,0,0,0,0,0,0,0,0,0,-1e-05,0,0,0,0,0,0,0.0075\n");
}

}  // namespace
}  // namespace wmr::metrics

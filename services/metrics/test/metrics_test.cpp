#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "wmr/metrics/percentile.hpp"
#include "wmr/metrics/samples.hpp"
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
  EXPECT_TRUE(LatencyPercentilesUs({}).is_null());
  const nlohmann::json j = LatencyPercentilesUs({4000, 1000, 3000, 2000});
  EXPECT_EQ(j["samples"], 4);
  EXPECT_EQ(j["min"], 1.0);
  EXPECT_EQ(j["p50"], 2.0);  // 2 of 4 at or below 2 us
  EXPECT_EQ(j["p90"], 4.0);
  EXPECT_EQ(j["max"], 4.0);
}

}  // namespace
}  // namespace wmr::metrics

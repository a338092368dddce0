#include "budget.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace wmr::latency {
namespace {

// Cycle k: sensor at k*10ms, state +300us, command +400us, truth at (k+1)*10ms + 50us.
std::vector<CycleStamps> Synthetic(int n) {
  std::vector<CycleStamps> v;
  for (int k = 0; k < n; ++k) {
    CycleStamps c;
    c.seq = static_cast<std::uint64_t>(k);
    const std::int64_t t = std::int64_t{k} * 10'000'000;
    c.sensor_ns = t;
    c.state_ns = t + 300'000;
    c.command_ns = t + 400'000;
    c.truth_ns = t + 10'050'000;
    c.truth_command_seq = c.seq;
    v.push_back(c);
  }
  return v;
}

TEST(BudgetTest, HopsAndShares) {
  const auto j = ComputeBudget(Synthetic(100), 10.0);
  const auto& h = j["hops"];
  EXPECT_DOUBLE_EQ(h["sensor_to_command"]["us"]["p50"].get<double>(), 400.0);
  EXPECT_DOUBLE_EQ(h["sensor_to_state"]["us"]["p99"].get<double>(), 300.0);
  EXPECT_DOUBLE_EQ(h["state_to_command"]["us"]["max"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(h["command_to_applied"]["us"]["p50"].get<double>(), 9650.0);
  EXPECT_DOUBLE_EQ(h["sensor_to_applied"]["us"]["p50"].get<double>(), 10050.0);
  EXPECT_DOUBLE_EQ(h["slack_to_period"]["us"]["p50"].get<double>(), 9600.0);
  EXPECT_DOUBLE_EQ(h["sensor_to_command"]["share_of_period_pct"]["p50"].get<double>(), 4.0);
  EXPECT_EQ(j["cycles"]["applied_own_command"].get<int>(), 100);
  EXPECT_DOUBLE_EQ(j["sensor_interval_us"]["p50"].get<double>(), 10000.0);
}

TEST(BudgetTest, OlderCommandAndMissingStampsAreCountedNotMeasured) {
  auto v = Synthetic(10);
  v[3].truth_command_seq = 2;  // the plant applied the previous command: late
  v[5].command_ns.reset();     // the recorder lost the command
  v[7].truth_ns.reset();
  v[7].truth_command_seq.reset();
  const auto j = ComputeBudget(v, 10.0);
  EXPECT_EQ(j["cycles"]["applied_own_command"].get<int>(), 8);
  EXPECT_EQ(j["cycles"]["applied_older_or_safe_command"].get<int>(), 1);
  EXPECT_EQ(j["cycles"]["applied_but_command_not_recorded"].get<int>(), 1);
  EXPECT_EQ(j["hops"]["sensor_to_command"]["us"]["samples"].get<int>(), 9);
  EXPECT_EQ(j["hops"]["command_to_applied"]["us"]["samples"].get<int>(), 7);
  EXPECT_EQ(j["hops"]["sensor_to_applied"]["us"]["samples"].get<int>(), 8);
}

TEST(BudgetTest, EmptyRecordingGivesZeroSamples) {
  const auto j = ComputeBudget({}, 10.0);
  EXPECT_EQ(j["hops"]["sensor_to_command"]["us"]["samples"].get<int>(), 0);
  EXPECT_TRUE(j["hops"]["sensor_to_command"]["share_of_period_pct"].is_null());
}

}  // namespace
}  // namespace wmr::latency

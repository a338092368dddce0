// PeriodicExecutor on a ManualClock: time moves only when the test says so, so every count and
// every deadline is exact. One short wall-clock test checks the real pacer without any maximum.

#include "wmr/loop/periodic_executor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "wmr/loop/pacer.hpp"

namespace wmr::loop {
namespace {

using namespace std::chrono_literals;

ExecutorOptions Options(Nanoseconds period) {
  ExecutorOptions o;
  o.period = period;
  return o;
}

TEST(PeriodicExecutorTest, DeadlinesAreAbsoluteAndDoNotDrift) {
  // A period that is not a round number of anything, and work of random length below it: after
  // a million cycles every deadline is still exactly start + k * period.
  const Nanoseconds start{123'456'789};
  const Nanoseconds period{3'333'333};
  ManualClock clock(start);
  PeriodicExecutor ex(clock, Options(period));
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<std::int64_t> work(0, period.count() - 1);
  std::uint64_t mismatches = 0;
  ex.Run(
      [&](const CycleInfo& c) {
        if (c.deadline != start + period * static_cast<std::int64_t>(c.slot)) ++mismatches;
        if (c.slot != c.cycle || c.lateness != 0ns || c.skipped != 0 || c.dt != period) {
          ++mismatches;
        }
        clock.Advance(Nanoseconds{work(rng)});
        return CycleResult::kContinue;
      },
      1'000'000);
  EXPECT_EQ(mismatches, 0U);
  const ExecutorStats s = ex.stats();
  EXPECT_EQ(s.cycles, 1'000'000U);
  EXPECT_EQ(s.overruns, 0U);
  EXPECT_EQ(s.skipped, 0U);
  // The last sleep was for the slot after the last cycle.
  EXPECT_EQ(clock.last_deadline(), start + period * 999'999);
}

TEST(PeriodicExecutorTest, WakeUpLatenessDoesNotShiftLaterDeadlines) {
  // Every wake-up is 0.4 periods late (a slow host): the deadlines stay on the grid.
  const Nanoseconds period = 10ms;
  ManualClock clock;
  clock.wake_lateness = [](Nanoseconds) { return 4ms; };
  PeriodicExecutor ex(clock, Options(period));
  std::vector<Nanoseconds> deadlines;
  ex.Run(
      [&](const CycleInfo& c) {
        deadlines.push_back(c.deadline);
        EXPECT_EQ(c.lateness, 4ms);
        return CycleResult::kContinue;
      },
      100);
  ASSERT_EQ(deadlines.size(), 100U);
  for (std::size_t k = 0; k < deadlines.size(); ++k) EXPECT_EQ(deadlines[k], period * k);
  EXPECT_EQ(ex.stats().skipped, 0U);
  EXPECT_EQ(ex.stats().lateness.p50, 4ms);
  EXPECT_EQ(ex.stats().lateness.max, 4ms);
}

TEST(PeriodicExecutorTest, ShortOverrunIsCountedAndTheNextCycleRunsLateButNotSkipped) {
  ManualClock clock;
  PeriodicExecutor ex(clock, Options(10ms));
  std::vector<CycleInfo> cycles;
  ex.Run(
      [&](const CycleInfo& c) {
        cycles.push_back(c);
        if (c.slot == 5) clock.Advance(15ms);  // 1.5 periods of work
        return CycleResult::kContinue;
      },
      10);
  const ExecutorStats s = ex.stats();
  EXPECT_EQ(s.overruns, 1U);
  EXPECT_EQ(s.skipped, 0U);
  ASSERT_EQ(cycles.size(), 10U);
  EXPECT_EQ(cycles[6].slot, 6U);
  EXPECT_EQ(cycles[6].lateness, 5ms);  // ran at once, 5 ms after its slot
  EXPECT_EQ(cycles[7].lateness, 0ms);  // and the grid is kept
  EXPECT_EQ(cycles[9].deadline, 90ms);
}

TEST(PeriodicExecutorTest, LongOverrunSkipsTheSlotsThatPassedAndSaysHowMany) {
  ManualClock clock;
  std::vector<LoopWarning> warnings;
  ExecutorOptions o = Options(10ms);
  o.on_warning = [&](const LoopWarning& w) { warnings.push_back(w); };
  PeriodicExecutor ex(clock, o);
  std::vector<CycleInfo> cycles;
  ex.Run(
      [&](const CycleInfo& c) {
        cycles.push_back(c);
        if (c.slot == 3) clock.Advance(32ms);  // 3.2 periods: slots 4 and 5 pass entirely
        return CycleResult::kContinue;
      },
      6);
  ASSERT_EQ(cycles.size(), 6U);
  EXPECT_EQ(cycles[4].slot, 6U);
  EXPECT_EQ(cycles[4].skipped, 2U);
  EXPECT_EQ(cycles[4].dt, 30ms);
  EXPECT_EQ(cycles[4].lateness, 2ms);
  EXPECT_EQ(cycles[4].deadline, 60ms);
  EXPECT_EQ(cycles[5].slot, 7U);
  EXPECT_EQ(cycles[5].skipped, 0U);
  const ExecutorStats s = ex.stats();
  EXPECT_EQ(s.overruns, 1U);
  EXPECT_EQ(s.skipped, 2U);
  // The overrun is reported; the skip 0 ms later is within the throttle interval.
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_EQ(warnings[0].kind, LoopWarningKind::kOverrun);
  EXPECT_EQ(warnings[0].overrun, 22ms);  // ended at 62 ms, next slot was 40 ms
  EXPECT_EQ(s.warnings_suppressed, 1U);
}

TEST(PeriodicExecutorTest, StalledWakeUpSkipsMissedCycles) {
  ManualClock clock;
  clock.wake_lateness = [](Nanoseconds deadline) { return deadline == 50ms ? 25ms : 0ms; };
  PeriodicExecutor ex(clock, Options(10ms));
  std::vector<CycleInfo> cycles;
  ex.Run(
      [&](const CycleInfo& c) {
        cycles.push_back(c);
        return CycleResult::kContinue;
      },
      8);
  // Woke at 75 ms for the 50 ms slot: slots 5 and 6 are gone, slot 7 runs 5 ms late.
  ASSERT_EQ(cycles.size(), 8U);
  EXPECT_EQ(cycles[5].slot, 7U);
  EXPECT_EQ(cycles[5].skipped, 2U);
  EXPECT_EQ(cycles[5].lateness, 5ms);
  EXPECT_EQ(ex.stats().overruns, 0U);  // the work itself never overran
  EXPECT_EQ(ex.stats().skipped, 2U);
  EXPECT_EQ(ex.stats().lateness.max_total, 5ms);
}

TEST(PeriodicExecutorTest, WarningsAreThrottled) {
  ManualClock clock;
  std::vector<LoopWarning> warnings;
  ExecutorOptions o = Options(10ms);
  o.warning_interval = 1s;
  o.on_warning = [&](const LoopWarning& w) { warnings.push_back(w); };
  PeriodicExecutor ex(clock, o);
  // Every cycle overruns by 1 ms (11 ms of work): 100 overruns in about 1.1 s.
  ex.Run(
      [&](const CycleInfo&) {
        clock.Advance(11ms);
        return CycleResult::kContinue;
      },
      100);
  EXPECT_EQ(ex.stats().overruns, 100U);
  ASSERT_EQ(warnings.size(), 2U);  // at ~11 ms and at ~1.01 s
  EXPECT_EQ(warnings[0].suppressed, 0U);
  EXPECT_GT(warnings[1].suppressed, 80U);
  EXPECT_EQ(ex.stats().warnings_suppressed + warnings.size(), 100U + ex.stats().skipped);
  EXPECT_NE(Describe(warnings[1]).find("suppressed"), std::string::npos);
}

TEST(PeriodicExecutorTest, LatenessPercentilesOverTheWindow) {
  ManualClock clock;
  // Lateness 1, 2, ..., 100 us, then the window of 100 is refilled by 101..200 us.
  int k = 0;
  clock.wake_lateness = [&](Nanoseconds) { return std::chrono::microseconds(++k); };
  ExecutorOptions o = Options(10ms);
  o.lateness_window = 100;
  PeriodicExecutor ex(clock, o);
  ex.Run([](const CycleInfo&) { return CycleResult::kContinue; }, 100);
  LatenessStats l = ex.stats().lateness;
  EXPECT_EQ(l.samples, 100U);
  EXPECT_EQ(l.p50, 50us);
  EXPECT_EQ(l.p99, 99us);
  EXPECT_EQ(l.max, 100us);
  ex.Run([](const CycleInfo&) { return CycleResult::kContinue; }, 100);
  l = ex.stats().lateness;
  EXPECT_EQ(l.p50, 150us);
  EXPECT_EQ(l.max, 200us);
  EXPECT_EQ(l.max_total, 200us);
}

TEST(PeriodicExecutorTest, StopsOnRequestAndOnBodyResult) {
  ManualClock clock;
  PeriodicExecutor ex(clock, Options(10ms));
  ex.Run([&](const CycleInfo& c) {
    return c.cycle == 9 ? CycleResult::kStop : CycleResult::kContinue;
  });
  EXPECT_EQ(ex.stats().cycles, 10U);
  ex.Run([&](const CycleInfo& c) {
    if (c.cycle == 14) ex.RequestStop();
    return CycleResult::kContinue;
  });
  EXPECT_EQ(ex.stats().cycles, 15U);
}

TEST(PeriodicExecutorTest, AsFastAsPossibleAdvancesVirtualTimeByOnePeriodPerCycle) {
  AsFastAsPossiblePacer pacer;
  PeriodicExecutor ex(pacer, Options(10ms));
  Nanoseconds last{0};
  ex.Run(
      [&](const CycleInfo& c) {
        last = c.deadline;
        return CycleResult::kContinue;
      },
      14'000);  // the paper's 140 s run
  EXPECT_EQ(last, 139'990ms);
  EXPECT_EQ(ex.stats().overruns, 0U);
  EXPECT_EQ(ex.stats().skipped, 0U);
}

TEST(PeriodicExecutorTest, RejectsBadOptions) {
  ManualClock clock;
  EXPECT_THROW(PeriodicExecutor(clock, Options(0ns)), std::invalid_argument);
  ExecutorOptions o = Options(1ms);
  o.lateness_window = 0;
  EXPECT_THROW(PeriodicExecutor(clock, o), std::invalid_argument);
}

TEST(PeriodicExecutorTest, WallClockRunsOnItsGrid) {
  // Real time: at least (n - 1) periods pass between the first and the last cycle, and every
  // deadline is on the grid. No maximum is asserted (the VM stalls ~20 ms at times).
  WallClockPacer pacer;
  ExecutorOptions o = Options(5ms);
  o.minimal_timer_slack = true;
  PeriodicExecutor ex(pacer, o);
  Nanoseconds first{0}, last_woke{0};
  std::uint64_t last_slot = 0;
  bool on_grid = true;
  ex.Run(
      [&](const CycleInfo& c) {
        if (c.cycle == 0) first = c.deadline;
        if (c.deadline != first + 5ms * static_cast<std::int64_t>(c.slot)) on_grid = false;
        if (c.woke < c.deadline) on_grid = false;
        last_woke = c.woke;
        last_slot = c.slot;
        return CycleResult::kContinue;
      },
      20);
  EXPECT_TRUE(on_grid);
  EXPECT_GE(last_slot, 19U);
  EXPECT_GE(last_woke - first, 5ms * static_cast<std::int64_t>(last_slot));
  EXPECT_EQ(ex.stats().cycles, 20U);
}

}  // namespace
}  // namespace wmr::loop

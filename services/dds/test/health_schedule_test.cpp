// When a periodic health report is due: a period after the last one, so a long stall gives one
// report, not a burst. Time is given, not waited for.

#include <gtest/gtest.h>

#include "wmr/dds/health_reporter.hpp"

namespace wmr::dds {
namespace {

using std::chrono::milliseconds;

TEST(HealthSchedule, DueAPeriodAfterTheLastReportNotInABurstAfterAStall) {
  HealthSchedule s(milliseconds(1000));
  const HealthSchedule::Clock::time_point t0{milliseconds(50'000)};
  EXPECT_TRUE(s.Due(t0));  // nothing reported yet
  s.Reported(t0);
  EXPECT_FALSE(s.Due(t0 + milliseconds(999)));
  EXPECT_TRUE(s.Due(t0 + milliseconds(1000)));
  EXPECT_EQ(s.Next(), t0 + milliseconds(1000));
  // Blocked for 10 periods: one report on return, then the next a period later.
  const auto back = t0 + milliseconds(11'000);
  EXPECT_TRUE(s.Due(back));
  s.Reported(back);
  EXPECT_FALSE(s.Due(back + milliseconds(10)));
  EXPECT_TRUE(s.Due(back + milliseconds(1000)));
}

}  // namespace
}  // namespace wmr::dds

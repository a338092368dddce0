#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <stdexcept>

#include "wmr/app/log.hpp"
#include "wmr/app/stop_signal.hpp"

namespace wmr::app {
namespace {

TEST(StopSignal, SigtermRequestsStopAndRunsTheCallback) {
  StopSignal stop;
  std::atomic<int> called{0};
  stop.OnStop([&] { ++called; });
  EXPECT_FALSE(stop.WaitFor(std::chrono::milliseconds(10)));
  kill(getpid(), SIGTERM);
  ASSERT_TRUE(stop.WaitFor(std::chrono::seconds(5)));
  EXPECT_EQ(stop.signal_number(), SIGTERM);
  EXPECT_EQ(called.load(), 1);
}

TEST(StopSignal, RequestWithoutSignal) {
  StopSignal stop;
  stop.Request();
  EXPECT_TRUE(stop.requested());
  EXPECT_EQ(stop.signal_number(), 0);
}

TEST(Log, ParsesLevels) {
  EXPECT_EQ(ParseLogLevel("warn"), LogLevel::kWarn);
  EXPECT_THROW(ParseLogLevel("loud"), std::invalid_argument);
}

}  // namespace
}  // namespace wmr::app

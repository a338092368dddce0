// The cycle skeleton (cycle.hpp) and the lockstep waiter (lockstep.hpp) on a ManualClock and the
// as-fast pacer: every expected value is written from the definition (phase order, slot grid,
// timeout / slice), not read back from the code under test.

#include "wmr/loop/cycle.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "wmr/loop/lockstep.hpp"
#include "wmr/loop/pacer.hpp"

namespace wmr::loop {
namespace {

using namespace std::chrono_literals;

ExecutorOptions Options(Nanoseconds period) {
  ExecutorOptions o;
  o.period = period;
  return o;
}

struct Call {
  char phase;  // 'R', 'U', 'W'
  CycleInfo info;
};

// Records every phase call; stops in `stop_phase` of cycle `stop_cycle` if set.
class Recorder final : public CycleComponent {
 public:
  CycleResult Read(const CycleInfo& i) override { return Log('R', i); }
  CycleResult Update(const CycleInfo& i) override { return Log('U', i); }
  CycleResult Write(const CycleInfo& i) override { return Log('W', i); }

  std::vector<Call> calls;
  std::optional<char> stop_phase;
  std::uint64_t stop_cycle = 0;
  std::function<void(char, const CycleInfo&)> on_call;

 private:
  CycleResult Log(char phase, const CycleInfo& i) {
    calls.push_back({phase, i});
    if (on_call) on_call(phase, i);
    return stop_phase == phase && i.cycle == stop_cycle ? CycleResult::kStop
                                                        : CycleResult::kContinue;
  }
};

std::string Trace(const std::vector<Call>& calls) {
  std::string s;
  for (const Call& c : calls) s += c.phase + std::to_string(c.info.slot) + " ";
  return s;
}

TEST(CycleTest, ReadUpdateWriteInOrderEveryCycleWithTheSameInfo) {
  ManualClock clock(5ms);
  PeriodicExecutor ex(clock, Options(10ms));
  Recorder r;
  const CycleRunResult res = RunCycles(ex, r, 3);
  EXPECT_EQ(Trace(r.calls), "R0 U0 W0 R1 U1 W1 R2 U2 W2 ");
  EXPECT_EQ(res.cycles, 3U);
  EXPECT_FALSE(res.stopped_in.has_value());  // ended by max_cycles
  ASSERT_EQ(r.calls.size(), 9U);
  for (std::size_t n = 0; n < r.calls.size(); ++n) {
    const CycleInfo& i = r.calls[n].info;
    const std::int64_t k = static_cast<std::int64_t>(n / 3);
    EXPECT_EQ(i.deadline, 5ms + 10ms * k) << n;
    EXPECT_EQ(i.cycle, static_cast<std::uint64_t>(k)) << n;
    EXPECT_EQ(i.dt, 10ms) << n;
    EXPECT_EQ(i.skipped, 0U) << n;
  }
}

TEST(CycleTest, StopFromAnyPhaseEndsTheLoopThereAndSaysWhere) {
  const struct {
    char phase;
    CyclePhase expected;
    const char* trace;
  } cases[] = {
      {'R', CyclePhase::kRead, "R0 U0 W0 R1 U1 W1 R2 "},
      {'U', CyclePhase::kUpdate, "R0 U0 W0 R1 U1 W1 R2 U2 "},
      {'W', CyclePhase::kWrite, "R0 U0 W0 R1 U1 W1 R2 U2 W2 "},
  };
  for (const auto& c : cases) {
    AsFastAsPossiblePacer pacer;
    PeriodicExecutor ex(pacer, Options(1ms));
    Recorder r;
    r.stop_phase = c.phase;
    r.stop_cycle = 2;
    const CycleRunResult res = RunCycles(ex, r);  // no limit: only the stop ends it
    EXPECT_EQ(Trace(r.calls), c.trace) << c.phase;
    EXPECT_EQ(res.cycles, 3U) << c.phase;
    ASSERT_TRUE(res.stopped_in.has_value()) << c.phase;
    EXPECT_EQ(*res.stopped_in, c.expected) << c.phase;
    EXPECT_EQ(ex.stats().cycles, 3U) << c.phase;
  }
}

TEST(CycleTest, RequestStopFromAPhaseFinishesTheCycleAndEndsTheLoop) {
  ManualClock clock;
  PeriodicExecutor ex(clock, Options(10ms));
  Recorder r;
  r.on_call = [&](char phase, const CycleInfo& i) {
    if (phase == 'R' && i.cycle == 1) ex.RequestStop();
  };
  const CycleRunResult res = RunCycles(ex, r);
  EXPECT_EQ(Trace(r.calls), "R0 U0 W0 R1 U1 W1 ");
  EXPECT_EQ(res.cycles, 2U);
  EXPECT_FALSE(res.stopped_in.has_value());
}

TEST(CycleTest, SkippedSlotsAreReportedToEveryPhase) {
  // Woken 25 ms late for the 30 ms slot (a host stall): slots 3 and 4 have passed, slot 5 runs
  // at 55 ms with skipped = 2 and dt = 3 periods.
  ManualClock clock;
  clock.wake_lateness = [](Nanoseconds deadline) { return deadline == 30ms ? 25ms : 0ms; };
  PeriodicExecutor ex(clock, Options(10ms));
  Recorder r;
  // A plant integrates dt in each cycle: after the cycle of slot k its time must be the end of
  // that slot, (k + 1) * period, skipped slots included.
  Nanoseconds robot_time{0};
  std::vector<std::pair<std::uint64_t, Nanoseconds>> after_write;
  r.on_call = [&](char phase, const CycleInfo& i) {
    if (phase != 'W') return;
    robot_time += i.dt;
    after_write.emplace_back(i.slot, robot_time);
  };
  RunCycles(ex, r, 5);
  EXPECT_EQ(Trace(r.calls), "R0 U0 W0 R1 U1 W1 R2 U2 W2 R5 U5 W5 R6 U6 W6 ");
  for (std::size_t n = 9; n < 12; ++n) {
    EXPECT_EQ(r.calls[n].info.skipped, 2U) << n;
    EXPECT_EQ(r.calls[n].info.dt, 30ms) << n;
    EXPECT_EQ(r.calls[n].info.lateness, 5ms) << n;
    EXPECT_EQ(r.calls[n].info.deadline, 50ms) << n;
  }
  EXPECT_EQ(r.calls[12].info.skipped, 0U);
  EXPECT_EQ(r.calls[12].info.dt, 10ms);
  ASSERT_EQ(after_write.size(), 5U);
  for (const auto& [slot, t] : after_write) {
    EXPECT_EQ(t, 10ms * static_cast<std::int64_t>(slot + 1)) << slot;
  }
  EXPECT_EQ(ex.stats().skipped, 2U);
}

// A peer on a ManualClock: it answers sample k after `answer_after(k)` of waiting (never if
// negative); each wait advances the clock by what it waited.
struct FakePeer {
  ManualClock& clock;
  std::function<Nanoseconds(std::uint64_t)> answer_after;
  std::vector<std::pair<std::uint64_t, Nanoseconds>> waits;
  std::uint64_t waiting_for = ~0ULL;
  Nanoseconds waited{0};

  bool Wait(std::uint64_t k, Nanoseconds up_to) {
    waits.emplace_back(k, up_to);
    if (k != waiting_for) {
      waiting_for = k;
      waited = 0ns;
    }
    const Nanoseconds need = answer_after(k);
    if (need < 0ns || waited + up_to < need) {
      clock.Advance(up_to);
      waited += up_to;
      return false;
    }
    clock.Advance(need - waited);
    waited = need;
    return true;
  }
};

LockstepOptions Lockstep(Nanoseconds timeout, Nanoseconds slice) {
  LockstepOptions o;
  o.reply_timeout = timeout;
  o.wait_slice = slice;
  return o;
}

TEST(LockstepWaiterTest, AnswerWithinTheTimeoutIsWaitedForInSlices) {
  ManualClock clock;
  FakePeer peer{clock, [](std::uint64_t) { return 120ms; }, {}};
  LockstepWaiter w(
      clock, [&](std::uint64_t k, Nanoseconds up_to) { return peer.Wait(k, up_to); },
      Lockstep(1s, 50ms));
  EXPECT_EQ(w.Await(7), AnswerStatus::kAnswered);
  EXPECT_EQ(w.last_wait(), 120ms);
  // 50 + 50 + the answer 20 ms into the third slice.
  ASSERT_EQ(peer.waits.size(), 3U);
  for (const auto& [k, up_to] : peer.waits) {
    EXPECT_EQ(k, 7U);
    EXPECT_EQ(up_to, 50ms);
  }
}

TEST(LockstepWaiterTest, SilentPeerTimesOutAfterExactlyTheReplyTimeout) {
  ManualClock clock(1s);
  FakePeer peer{clock, [](std::uint64_t) { return -1ns; }, {}};
  LockstepWaiter w(
      clock, [&](std::uint64_t k, Nanoseconds up_to) { return peer.Wait(k, up_to); },
      Lockstep(200ms, 30ms));
  EXPECT_EQ(w.Await(3), AnswerStatus::kTimedOut);
  EXPECT_EQ(w.last_wait(), 200ms);
  EXPECT_EQ(clock.Now(), 1200ms);
  // ceil(200 / 30) = 7 waits: six of 30 ms and the 20 ms left.
  ASSERT_EQ(peer.waits.size(), 7U);
  EXPECT_EQ(peer.waits.back().second, 20ms);
}

TEST(LockstepWaiterTest, StopRequestEndsTheWaitWithinOneSlice) {
  ManualClock clock;
  FakePeer peer{clock, [](std::uint64_t) { return -1ns; }, {}};
  LockstepOptions o = Lockstep(5s, 50ms);
  o.stop_requested = [&] { return peer.waits.size() >= 2; };
  LockstepWaiter w(
      clock, [&](std::uint64_t k, Nanoseconds up_to) { return peer.Wait(k, up_to); }, o);
  EXPECT_EQ(w.Await(0), AnswerStatus::kStopped);
  EXPECT_EQ(w.last_wait(), 100ms);
}

// A lockstep component: Read waits for the answer to its sample; a peer that never answers
// ends the loop in Read of that cycle, after the timeout.
class LockstepComponent final : public CycleComponent {
 public:
  explicit LockstepComponent(LockstepWaiter& w) : waiter_(w) {}
  CycleResult Read(const CycleInfo& i) override {
    status = waiter_.Await(i.slot);
    return status == AnswerStatus::kAnswered ? CycleResult::kContinue : CycleResult::kStop;
  }
  CycleResult Update(const CycleInfo&) override { return CycleResult::kContinue; }
  CycleResult Write(const CycleInfo& i) override {
    deadlines.push_back(i.deadline);
    return CycleResult::kContinue;
  }
  AnswerStatus status = AnswerStatus::kAnswered;
  std::vector<Nanoseconds> deadlines;

 private:
  LockstepWaiter& waiter_;
};

TEST(LockstepWaiterTest, PeerThatStopsAnsweringEndsTheLoopAfterTheTimeoutCountedInCycles) {
  // The peer answers samples 0..4 after 3 ms of (wall) waiting each and never answers 5.
  ManualClock wall;
  FakePeer peer{wall, [](std::uint64_t k) { return k < 5 ? 3ms : -1ns; }, {}};
  LockstepWaiter w(
      wall, [&](std::uint64_t k, Nanoseconds up_to) { return peer.Wait(k, up_to); },
      Lockstep(500ms, 50ms));
  AsFastAsPossiblePacer virtual_time;
  PeriodicExecutor ex(virtual_time, Options(10ms));
  LockstepComponent c(w);
  const CycleRunResult res = RunCycles(ex, c);  // no limit: only the timeout ends it
  EXPECT_EQ(res.cycles, 6U);                    // cycles 0..5 started, 5 ended in Read
  ASSERT_TRUE(res.stopped_in.has_value());
  EXPECT_EQ(*res.stopped_in, CyclePhase::kRead);
  EXPECT_EQ(c.status, AnswerStatus::kTimedOut);
  ASSERT_EQ(c.deadlines.size(), 5U);  // five complete cycles, on the virtual grid
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(c.deadlines[k], 10ms * k);
  EXPECT_EQ(w.last_wait(), 500ms);
  EXPECT_EQ(wall.Now(), 5 * 3ms + 500ms);
  // Virtual time: the waits cost the executor nothing.
  EXPECT_EQ(ex.stats().overruns, 0U);
  EXPECT_EQ(ex.stats().skipped, 0U);
}

TEST(LockstepWaiterTest, RejectsBadOptions) {
  ManualClock clock;
  auto never = [](std::uint64_t, Nanoseconds) { return false; };
  EXPECT_THROW(LockstepWaiter(clock, never, Lockstep(0ns, 1ms)), std::invalid_argument);
  EXPECT_THROW(LockstepWaiter(clock, never, Lockstep(1s, 0ns)), std::invalid_argument);
  EXPECT_THROW(LockstepWaiter(clock, WaitForAnswer{}, Lockstep(1s, 1ms)), std::invalid_argument);
}

}  // namespace
}  // namespace wmr::loop

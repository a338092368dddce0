// The link-quality window of PROTOCOL.md section 3: > 10 % of frames rejected over 1 s.
#include "wmr/serial/link_quality.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace wmr::serial {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// 100 frames per second, one every 10 ms from t0, `rejected_every` n-th one rejected (0: none).
void Feed(LinkQualityWindow& w, std::int64_t t0, int frames, int rejected_every) {
  for (int i = 0; i < frames; ++i) {
    const bool bad = rejected_every > 0 && (i + 1) % rejected_every == 0;
    w.Add(t0 + i * 10 * kMs, bad ? 0 : 1, bad ? 1 : 0);
  }
}

TEST(LinkQuality, TenPercentIsNotBadElevenIs) {
  LinkQualityWindow w{LinkQualityParams{}};
  Feed(w, 0, 100, 10);  // 10 of 100 rejected: exactly 10 %, not more
  LinkQuality q = w.Evaluate(990 * kMs);
  EXPECT_EQ(q.frames, 100u);
  EXPECT_EQ(q.rejected, 10u);
  EXPECT_DOUBLE_EQ(q.ratio, 0.10);
  EXPECT_FALSE(q.bad);
  w.Reset();
  Feed(w, 0, 100, 9);  // 11 of 100
  q = w.Evaluate(990 * kMs);
  EXPECT_EQ(q.rejected, 11u);
  EXPECT_TRUE(q.bad);
}

TEST(LinkQuality, TheThresholdIsAParameter) {
  LinkQualityParams p;
  p.max_rejected_ratio = 0.01;
  LinkQualityWindow w{p};
  Feed(w, 0, 100, 100);  // 1 of 100: exactly 1 %
  EXPECT_FALSE(w.Evaluate(990 * kMs).bad);
  w.Reset();
  Feed(w, 0, 100, 50);  // 2 of 100
  EXPECT_TRUE(w.Evaluate(990 * kMs).bad);
}

TEST(LinkQuality, OldFramesLeaveTheWindow) {
  LinkQualityWindow w{LinkQualityParams{}};
  Feed(w, 0, 100, 4);  // 25 % in the first second
  EXPECT_TRUE(w.Evaluate(995 * kMs).bad);
  Feed(w, 1000 * kMs, 100, 0);  // a clean second
  const LinkQuality q = w.Evaluate(1995 * kMs);
  EXPECT_EQ(q.rejected, 0u);
  EXPECT_EQ(q.frames, 100u);
  EXPECT_FALSE(q.bad);
  // Half-way: the bad frames of the last 0.5 s of the first second are still in the window.
  LinkQualityWindow h{LinkQualityParams{}};
  Feed(h, 0, 100, 4);
  Feed(h, 1000 * kMs, 50, 0);
  const LinkQuality mid = h.Evaluate(1495 * kMs);
  EXPECT_EQ(mid.frames, 100u);   // buckets 0.5 .. 1.4 s
  EXPECT_EQ(mid.rejected, 13u);  // frames 52, 56, .., 100 of the first second
  EXPECT_TRUE(mid.bad);
  // Silence empties it.
  EXPECT_EQ(h.Evaluate(5000 * kMs).frames, 0u);
}

TEST(LinkQuality, NoVerdictBelowTheMinimumFrameCount) {
  LinkQualityWindow w{LinkQualityParams{}};
  Feed(w, 0, 10, 2);  // HEARTBEATs only: 10 frames, half rejected
  const LinkQuality q = w.Evaluate(100 * kMs);
  EXPECT_DOUBLE_EQ(q.ratio, 0.5);
  EXPECT_FALSE(q.bad);
}

TEST(LinkQuality, ThresholdOneNeverTrips) {
  LinkQualityParams p;
  p.max_rejected_ratio = 1.0;
  LinkQualityWindow w{p};
  w.Add(0, 0, 1000);
  EXPECT_DOUBLE_EQ(w.Evaluate(0).ratio, 1.0);
  EXPECT_FALSE(w.Evaluate(0).bad);
}

TEST(LinkQuality, TimeNeverRunsBackwards) {
  LinkQualityWindow w{LinkQualityParams{}};
  w.Add(5000 * kMs, 60, 0);
  w.Add(10 * kMs, 0, 60);  // counted at 5 s, not in a long-gone bucket
  const LinkQuality q = w.Evaluate(5000 * kMs);
  EXPECT_EQ(q.frames, 120u);
  EXPECT_TRUE(q.bad);
}

TEST(LinkQuality, BadParametersAreRefused) {
  LinkQualityParams p;
  p.max_rejected_ratio = 1.5;
  EXPECT_THROW(LinkQualityWindow{p}, std::invalid_argument);
  p = {};
  p.buckets = 0;
  EXPECT_THROW(LinkQualityWindow{p}, std::invalid_argument);
  p = {};
  p.window_ns = 0;
  EXPECT_THROW(LinkQualityWindow{p}, std::invalid_argument);
}

}  // namespace
}  // namespace wmr::serial

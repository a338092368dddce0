// The bit-level line of the gpsim module: the transmitter's waveform decoded by an independent
// reading of the 8N1 frame, the receiver fed a hand-made waveform, and the pacer on a stepped
// clock.
#include "uart_line.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace wmr::firmware {
namespace {

constexpr std::uint32_t kBit = 44;

// Runs the transmitter to idle: the level at every cycle from `start`.
std::vector<bool> Waveform(UartTransmitter& tx, std::uint64_t start, std::vector<int>* finished) {
  std::vector<bool> line;
  std::uint64_t now = start;
  bool level = true;
  for (;;) {
    const auto s = tx.Advance(now);
    if (s.finished) finished->push_back(*s.finished);
    level = s.level;
    if (!s.next) break;
    while (now < *s.next) {
      line.push_back(level);
      ++now;
    }
  }
  return line;
}

TEST(UartTransmitter, SendsEightNOneLsbFirstBackToBack) {
  UartTransmitter tx(kBit);
  tx.Queue(0xA5);
  tx.Queue(0x00);
  std::vector<int> finished;
  const std::vector<bool> line = Waveform(tx, 1000, &finished);
  ASSERT_EQ(line.size(), 2u * 10u * kBit);
  // Read each bit in its middle, as a receiver would: start 0, data LSB first, stop 1.
  for (int frame = 0; frame < 2; ++frame) {
    const int expected = frame == 0 ? 0xA5 : 0x00;
    auto bit = [&](int i) { return line[(frame * 10 + i) * kBit + kBit / 2]; };
    EXPECT_FALSE(bit(0));
    int byte = 0;
    for (int i = 0; i < 8; ++i) byte |= (bit(1 + i) ? 1 : 0) << i;
    EXPECT_EQ(byte, expected);
    EXPECT_TRUE(bit(9));
  }
  EXPECT_EQ(finished, (std::vector<int>{0xA5, 0x00}));
  EXPECT_FALSE(tx.busy());
}

TEST(UartReceiver, DecodesAFrameAndFlagsAFramingError) {
  // 0x3C with a good stop bit, then 0xFF with the stop bit held low.
  for (const bool good_stop : {true, false}) {
    UartReceiver rx(kBit);
    const int byte = good_stop ? 0x3C : 0xFF;
    auto level_at = [&](std::uint64_t t) {  // the line, the frame starting at cycle 500
      const std::uint64_t i = (t - 500) / kBit;
      if (i == 0) return false;
      if (i <= 8) return ((byte >> (i - 1)) & 1) != 0;
      return good_stop;
    };
    auto next = rx.OnFallingEdge(500);
    ASSERT_TRUE(next.has_value());
    EXPECT_EQ(*next, 500 + kBit / 2);
    EXPECT_FALSE(rx.OnFallingEdge(510).has_value());  // inside the frame
    UartReceiver::Sample s;
    int samples = 0;
    while (next) {
      s = rx.OnSample(*next, level_at(*next));
      next = s.next;
      ++samples;
    }
    EXPECT_EQ(samples, 10);
    EXPECT_EQ(s.byte.has_value(), good_stop);
    if (good_stop) {
      EXPECT_EQ(*s.byte, byte);
    }
    EXPECT_EQ(s.framing_error, !good_stop);
  }
}

TEST(UartReceiver, AShortPulseIsAGlitchNotAFrame) {
  UartReceiver rx(kBit);
  const auto first = rx.OnFallingEdge(0);
  const auto s = rx.OnSample(*first, true);
  EXPECT_TRUE(s.glitch);
  EXPECT_FALSE(s.next.has_value());
  EXPECT_FALSE(rx.busy());
}

TEST(UartLine, RejectsABitTimeTooShortToSample) {
  EXPECT_THROW(UartTransmitter(3), std::invalid_argument);
  EXPECT_THROW(UartReceiver(0), std::invalid_argument);
}

TEST(WallPacer, WaitsWhenAheadAndResyncsAfterALongLag) {
  WallPacer p(100'000'000);
  EXPECT_EQ(p.WaitNs(5'000'000, 1'000'000), 4'000'000);  // sim ahead by 4 ms
  EXPECT_EQ(p.WaitNs(5'000'000, 55'000'000), 0);         // 50 ms behind: run free
  EXPECT_EQ(p.resyncs(), 0u);
  EXPECT_EQ(p.WaitNs(10'000'000, 310'000'000), 0);  // a 300 ms stall: resync
  EXPECT_EQ(p.resyncs(), 1u);
  // From now on sim 10 ms is wall 310 ms: 1 ms more of sim time is 1 ms of waiting.
  EXPECT_EQ(p.WaitNs(11'000'000, 310'000'000), 1'000'000);
  EXPECT_EQ(p.max_lag_ns(), 300'000'000);
}

TEST(WallPacer, LeadsByTheAllowanceAndNoMore) {
  WallPacer p(100'000'000);
  EXPECT_EQ(p.WaitNs(5'000'000, 1'000'000, 10'000'000), 0);           // 4 ms ahead, 10 allowed
  EXPECT_EQ(p.WaitNs(14'000'000, 1'000'000, 10'000'000), 3'000'000);  // 13 ahead: back to 10
  EXPECT_EQ(p.WaitNs(14'000'000, 1'000'000), 13'000'000);  // the exchange over: wait it all
  EXPECT_EQ(p.max_lead_ns(), 13'000'000);
  EXPECT_EQ(p.WallOf(14'000'000), 14'000'000);
  EXPECT_EQ(p.WaitNs(15'000'000, 315'000'000, 10'000'000), 0);  // 300 ms behind: resync
  EXPECT_EQ(p.WallOf(15'000'000), 315'000'000);
}

TEST(ReleaseQueue, HoldsEachByteUntilItsWallTime) {
  ReleaseQueue q;
  q.Hold(0x00, 1'000);
  q.Hold(0x41, 2'000);
  q.Hold(0x42, 3'000);
  EXPECT_EQ(q.last_due_ns(), 3'000);
  EXPECT_TRUE(q.TakeDue(999).empty());
  EXPECT_EQ(q.TakeDue(2'500), (std::deque<std::uint8_t>{0x00, 0x41}));
  EXPECT_EQ(q.size(), 1u);
  q.Hold(0x43, 2'000);  // earlier than the last held (a clock step): kept in order
  EXPECT_EQ(q.last_due_ns(), 3'000);
  EXPECT_TRUE(q.TakeDue(2'999).empty());
  EXPECT_EQ(q.TakeDue(3'000), (std::deque<std::uint8_t>{0x42, 0x43}));
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace wmr::firmware

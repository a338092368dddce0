// The board half (plain C) driven from C++ the way the firmware drives it: one byte at a time.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "test_frames.h"
#include "wmr_link.h"

namespace wmr::serial::test {
namespace {

struct Pushed {
  std::vector<wmr_msg> messages;
  std::vector<wmr_link_status> errors;
};

Pushed PushAll(wmr_link_rx& rx, const Bytes& bytes) {
  Pushed p;
  for (std::uint8_t b : bytes) {
    wmr_msg m;
    const wmr_link_status s = wmr_link_rx_push(&rx, b, &m);
    if (s == WMR_LINK_MSG_READY) {
      p.messages.push_back(m);
    } else if (s != WMR_LINK_NEED_MORE && s != WMR_LINK_DISCARDED) {
      p.errors.push_back(s);
    }
  }
  return p;
}

class LinkC : public ::testing::Test {
 protected:
  void SetUp() override { wmr_link_rx_init(&rx_); }
  wmr_link_rx rx_;
};

TEST(LinkCSizes, FitTheBoard) {
  EXPECT_EQ(WMR_LINK_MAX_FRAME, 24u);
  EXPECT_EQ(WMR_LINK_MAX_ENCODED, 27u);
  // The receiver's RAM on a 368-byte PIC16F877 (the host's padding may add a byte or two).
  EXPECT_LE(sizeof(wmr_link_rx), 48u);
  for (std::uint8_t id : kAllIds) EXPECT_LE(wmr_link_payload_length(id), WMR_LINK_MAX_PAYLOAD);
}

TEST(LinkCGolden, HeartbeatBytes) {
  // Pinned by hand: 01 30 05 04 | 34 12 05 00 | CRC 0xD189, COBS, delimiters.
  wmr_msg m{};
  m.id = WMR_MSG_HEARTBEAT;
  m.seq = 5;
  m.u.heartbeat = {0x1234, 0x05, 0x00};
  const Bytes expected = {0x00, 0x08, 0x01, 0x30, 0x05, 0x04, 0x34,
                          0x12, 0x05, 0x03, 0xD1, 0x89, 0x00};
  EXPECT_EQ(EncodeWire(m), expected);
}

TEST_F(LinkC, EveryMessageByteAtATime) {
  std::mt19937_64 rng(1);
  std::uint8_t seq = 0;
  for (int round = 0; round < 100; ++round) {
    for (std::uint8_t id : kAllIds) {
      const wmr_msg sent = RandomWire(rng, id, seq++);
      const Bytes bytes = EncodeWire(sent);
      ASSERT_FALSE(bytes.empty());
      ASSERT_LE(bytes.size(), WMR_LINK_MAX_ENCODED);
      const Pushed p = PushAll(rx_, bytes);
      ASSERT_TRUE(p.errors.empty());
      ASSERT_EQ(p.messages.size(), 1u);
      EXPECT_EQ(p.messages[0].version, WMR_LINK_VERSION);
      // Equal messages encode to equal bytes (comparing unions field by field would not be
      // simpler, and this leaves the host half out of the board half's test).
      EXPECT_EQ(EncodeWire(p.messages[0]), bytes);
    }
  }
  EXPECT_EQ(rx_.counters.frames_ok, 100 * std::size(kAllIds));
  EXPECT_EQ(rx_.counters.crc_errors + rx_.counters.length_errors, 0);
}

TEST_F(LinkC, IdleDelimitersAreNotErrors) {
  const Pushed p = PushAll(rx_, Bytes(10, 0x00));
  EXPECT_TRUE(p.messages.empty());
  EXPECT_TRUE(p.errors.empty());
}

TEST_F(LinkC, BadCrcRejected) {
  Bytes f = RawFrame(1, WMR_MSG_HEARTBEAT, 0, 4, {0x34, 0x12, 0x05, 0x00});
  f[5] ^= 0x10;  // a payload byte (non-zero either way)
  const Pushed p = PushAll(rx_, f);
  EXPECT_TRUE(p.messages.empty());
  EXPECT_EQ(p.errors, std::vector<wmr_link_status>{WMR_LINK_ERR_CRC});
  EXPECT_EQ(rx_.counters.crc_errors, 1);
}

TEST_F(LinkC, UnknownVersionRejectedAndRemembered) {
  const Pushed p = PushAll(rx_, RawFrame(2, WMR_MSG_HEARTBEAT, 0, 4, {1, 2, 3, 4}));
  EXPECT_EQ(p.errors, std::vector<wmr_link_status>{WMR_LINK_ERR_VERSION});
  EXPECT_EQ(rx_.counters.version_errors, 1);
  EXPECT_EQ(rx_.last_foreign_version, 2);
}

TEST_F(LinkC, UnknownIdRejected) {
  const Pushed p = PushAll(rx_, RawFrame(1, 0x7F, 0, 4, {1, 2, 3, 4}));
  EXPECT_EQ(p.errors, std::vector<wmr_link_status>{WMR_LINK_ERR_UNKNOWN_ID});
  EXPECT_EQ(rx_.counters.unknown_id_errors, 1);
}

TEST_F(LinkC, LengthMustMatchTheId) {
  // Length byte agrees with the bytes, but HEARTBEAT is 4 bytes, not 5.
  PushAll(rx_, RawFrame(1, WMR_MSG_HEARTBEAT, 0, 5, {1, 2, 3, 4, 5}));
  // Length byte says 4, but 5 bytes follow.
  PushAll(rx_, RawFrame(1, WMR_MSG_HEARTBEAT, 0, 4, {1, 2, 3, 4, 5}));
  // A runt: one byte.
  PushAll(rx_, {0x00, 0x02, 0x01, 0x00});
  EXPECT_EQ(rx_.counters.length_errors, 3);
  EXPECT_EQ(rx_.counters.frames_ok, 0);
}

TEST_F(LinkC, RangeChecksOnReceive) {
  // SENSOR_REPORT with adc_linear = 1024: CRC-valid, but no 10-bit A/D produces it.
  Bytes payload(WMR_LEN_SENSOR_REPORT, 0x01);
  payload[0] = 0x00;
  payload[1] = 0x04;
  PushAll(rx_, RawFrame(1, WMR_MSG_SENSOR_REPORT, 0, WMR_LEN_SENSOR_REPORT, payload));
  // SETPOINT with a reserved flag bit.
  Bytes sp(WMR_LEN_SETPOINT, 0x00);
  sp[7] = 0x81;
  PushAll(rx_, RawFrame(1, WMR_MSG_SETPOINT, 0, WMR_LEN_SETPOINT, sp));
  EXPECT_EQ(rx_.counters.range_errors, 2);
}

TEST_F(LinkC, CobsBlockCutByDelimiter) {
  const Pushed p = PushAll(rx_, {0x00, 0x05, 0x11, 0x22, 0x00});
  EXPECT_EQ(p.errors, std::vector<wmr_link_status>{WMR_LINK_ERR_COBS});
}

TEST_F(LinkC, OverlongFrameDiscardedUntilDelimiter) {
  Bytes junk(60, 0x5A);
  const Bytes good = RawFrame(1, WMR_MSG_HEARTBEAT, 9, 4, {1, 2, 3, 4});
  Bytes stream = junk;
  stream.insert(stream.end(), good.begin(), good.end());
  const Pushed p = PushAll(rx_, stream);
  EXPECT_EQ(p.errors, std::vector<wmr_link_status>{WMR_LINK_ERR_OVERLONG});
  ASSERT_EQ(p.messages.size(), 1u);
  EXPECT_EQ(p.messages[0].seq, 9);
  EXPECT_EQ(rx_.counters.overlong_errors, 1);
  EXPECT_GT(rx_.counters.discarded_bytes, 0);
}

TEST(LinkCEncode, RefusesInvalidMessages) {
  wmr_msg m{};
  std::uint8_t out[WMR_LINK_MAX_ENCODED];
  std::size_t n = 99;
  m.id = 0x7F;
  EXPECT_EQ(wmr_link_encode(&m, out, sizeof(out), &n), WMR_LINK_ERR_UNKNOWN_ID);
  EXPECT_EQ(n, 0u);
  m.id = WMR_MSG_SIM_SENSOR;
  m.u.sim_sensor.adc_rotary = 1024;
  EXPECT_EQ(wmr_link_encode(&m, out, sizeof(out), &n), WMR_LINK_ERR_RANGE);
  m.u.sim_sensor.adc_rotary = 1023;
  EXPECT_EQ(wmr_link_encode(&m, out, 10, &n), WMR_LINK_ERR_BUFFER);
  EXPECT_EQ(wmr_link_encode(&m, out, sizeof(out), &n), WMR_LINK_MSG_READY);
}

TEST(LinkCEncode, LongestFrameFitsTheTransmitBuffer) {
  wmr_msg m{};
  m.id = WMR_MSG_BOARD_SETPOINT;
  m.seq = 0x11;
  m.u.board_setpoint = {0x0101, 0x0101, 0x0101, 0x0101, 0x0101, 0x0101, 0x0101, 0x0101, 1, 1};
  const Bytes b = EncodeWire(m);
  EXPECT_EQ(b.size(), WMR_LINK_MAX_ENCODED);  // 24 decoded + 1 COBS + 2 delimiters
}

}  // namespace
}  // namespace wmr::serial::test

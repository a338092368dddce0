// PARAM_SET (0x50) and PARAM_ACK (0x51), PROTOCOL.md 2 "Live parameters": the bytes, both halves,
// and what a damaged frame becomes. The golden frames were computed by a separate Python script
// (struct.pack, a bitwise CRC-16/CCITT-FALSE and COBS written from PROTOCOL.md), not by this code.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "test_frames.h"
#include "wmr/serial/codec.h"
#include "wmr/serial/stream_decoder.h"
#include "wmr_link.h"

namespace wmr::serial::test {
namespace {

// request 0x1234, apply before board sample 1280, k1, MORE, 2.5 in Q8.24 (0x02800000); seq 3.
const Bytes kParamSetGolden = {0x00, 0x07, 0x01, 0x50, 0x03, 0x0C, 0x34, 0x12, 0x02, 0x05, 0x01,
                               0x03, 0x01, 0x01, 0x01, 0x05, 0x80, 0x02, 0x27, 0xB4, 0x00};
// request 0xBEEF, apply next, theta, -1.25 in Q8.24; seq 255.
const Bytes kParamSetNegativeGolden = {0x00, 0x0C, 0x01, 0x50, 0xFF, 0x0C, 0xEF,
                                       0xBE, 0xFF, 0xFF, 0xFF, 0xFF, 0x08, 0x01,
                                       0x01, 0x05, 0xC0, 0xFE, 0xFE, 0x3B, 0x00};
// request 0x1234, OK, no flags, applied at board sample 1280, answers SIM_SENSOR 0x2A; seq 7.
const Bytes kParamAckGolden = {0x00, 0x07, 0x01, 0x51, 0x07, 0x09, 0x34, 0x12, 0x01,
                               0x01, 0x02, 0x05, 0x01, 0x04, 0x2A, 0x6B, 0x2B, 0x00};

std::vector<Message> DecodeAll(const Bytes& bytes, StreamDecoder& d) {
  std::vector<Message> out;
  d.Push(bytes, out);
  return out;
}

TEST(ParamFrames, IdsAndLengthsAreNewAndFit) {
  EXPECT_EQ(wmr_link_payload_length(WMR_MSG_PARAM_SET), 12u);
  EXPECT_EQ(wmr_link_payload_length(WMR_MSG_PARAM_ACK), 9u);
  EXPECT_LE(WMR_LEN_PARAM_SET, WMR_LINK_MAX_PAYLOAD);
  // The ids of version 1 before them are still what they were; 0x50/0x51 were free.
  for (std::uint8_t id : {WMR_MSG_HELLO, WMR_MSG_HELLO_ACK, WMR_MSG_SENSOR_REPORT, WMR_MSG_SETPOINT,
                          WMR_MSG_SIM_SENSOR, WMR_MSG_BOARD_SETPOINT, WMR_MSG_HEARTBEAT,
                          WMR_MSG_FAULT, WMR_MSG_ESTOP}) {
    EXPECT_NE(id, WMR_MSG_PARAM_SET);
    EXPECT_NE(id, WMR_MSG_PARAM_ACK);
  }
}

TEST(ParamFrames, GoldenBytesFromTheHostHalf) {
  EXPECT_EQ(Encode(Message{3, ParamSet{0x1234, 1280, WMR_PARAM_K1, true, 0x02800000}}),
            kParamSetGolden);
  EXPECT_EQ(Encode(Message{
                255, ParamSet{0xBEEF, WMR_PARAM_APPLY_NEXT, WMR_PARAM_THETA, false, -20971520}}),
            kParamSetNegativeGolden);
  EXPECT_EQ(Encode(Message{7, ParamAck{0x1234, WMR_PARAM_OK, false, 1280, 0x2A}}), kParamAckGolden);
}

TEST(ParamFrames, GoldenBytesDecodeInTheBoardHalf) {
  wmr_link_rx rx;
  wmr_link_rx_init(&rx);
  wmr_msg m{};
  int ready = 0;
  for (std::uint8_t b : kParamSetNegativeGolden) {
    if (wmr_link_rx_push(&rx, b, &m) == WMR_LINK_MSG_READY) ++ready;
  }
  ASSERT_EQ(ready, 1);
  EXPECT_EQ(m.id, WMR_MSG_PARAM_SET);
  EXPECT_EQ(m.seq, 255);
  EXPECT_EQ(m.u.param_set.request_id, 0xBEEF);
  EXPECT_EQ(m.u.param_set.apply_seq, WMR_PARAM_APPLY_NEXT);
  EXPECT_EQ(m.u.param_set.param_id, WMR_PARAM_THETA);
  EXPECT_EQ(m.u.param_set.flags, 0);
  EXPECT_EQ(m.u.param_set.value, -20971520);  // -1.25 * 2^24: the sign survives the reader
}

TEST(ParamFrames, RoundTripAtTheEndsOfEveryField) {
  StreamDecoder d;
  const std::int32_t values[] = {std::numeric_limits<std::int32_t>::min(), -1, 0, 1,
                                 std::numeric_limits<std::int32_t>::max()};
  std::uint8_t seq = 0;
  for (std::int32_t v : values) {
    for (std::uint32_t at : {0u, 1u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu}) {
      const Message set{seq++, ParamSet{0xFFFF, at, 0xFF, (v & 1) != 0, v}};
      const Message ack{seq++, ParamAck{0x0001, 0xFF, true, at, 0xFF}};
      for (const Message& m : {set, ack}) {
        const std::vector<Message> got = DecodeAll(Encode(m), d);
        ASSERT_EQ(got.size(), 1u);
        EXPECT_EQ(got[0], m);
      }
    }
  }
  EXPECT_EQ(d.counters().rejected_frames(), 0u);
}

TEST(ParamFrames, ReservedFlagBitsAreRejectedNotDelivered) {
  wmr_msg m{};
  m.id = WMR_MSG_PARAM_SET;
  m.u.param_set.flags = 0x02;
  std::uint8_t out[WMR_LINK_MAX_ENCODED];
  std::size_t n = 0;
  EXPECT_EQ(wmr_link_encode(&m, out, sizeof out, &n), WMR_LINK_ERR_RANGE);
  // The same frame built by hand with a good CRC: the receiver counts a range error.
  Bytes raw = {WMR_LINK_VERSION,
               WMR_MSG_PARAM_SET,
               0,
               WMR_LEN_PARAM_SET,
               1,
               0,
               0xFF,
               0xFF,
               0xFF,
               0xFF,
               WMR_PARAM_K1,
               0x02,
               0,
               0,
               0,
               1};
  const std::uint16_t crc = wmr_crc16(raw.data(), raw.size());
  raw.push_back(static_cast<std::uint8_t>(crc >> 8));
  raw.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  Bytes wire(WMR_LINK_MAX_ENCODED);
  const std::size_t k = wmr_cobs_encode(raw.data(), raw.size(), wire.data() + 1, wire.size() - 2);
  ASSERT_GT(k, 0u);
  wire.resize(k + 2);
  wire[0] = 0;
  wire[k + 1] = 0;
  StreamDecoder d;
  EXPECT_TRUE(DecodeAll(wire, d).empty());
  EXPECT_EQ(d.counters().range_errors, 1u);
}

// Every single-bit flip and every cut of a PARAM_SET or PARAM_ACK: never delivered as a message
// (a flipped bit is within the CRC's Hamming distance; a cut changes the length), and the next
// good frame is received.
TEST(ParamFrames, EveryFlippedBitAndEveryCutIsRejected) {
  for (const Bytes& good : {kParamSetGolden, kParamSetNegativeGolden, kParamAckGolden}) {
    for (std::size_t i = 1; i + 1 < good.size(); ++i) {
      for (int bit = 0; bit < 8; ++bit) {
        Bytes bad = good;
        bad[i] = static_cast<std::uint8_t>(bad[i] ^ (1u << bit));
        StreamDecoder d;
        Bytes stream = bad;
        stream.insert(stream.end(), good.begin(), good.end());
        const std::vector<Message> got = DecodeAll(stream, d);
        ASSERT_EQ(got.size(), 1u) << "byte " << i << " bit " << bit;
        EXPECT_EQ(got[0], DecodeAll(good, d)[0]);
        EXPECT_GE(d.counters().rejected_frames(), 1u);
      }
    }
    for (std::size_t cut = 2; cut + 1 < good.size(); ++cut) {
      Bytes bad(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(cut));
      bad.push_back(0x00);
      StreamDecoder d;
      EXPECT_TRUE(DecodeAll(bad, d).empty()) << "cut at " << cut;
      EXPECT_EQ(d.counters().rejected_frames(), 1u);
    }
  }
}

TEST(ParamFrames, TheLengthByteMustMatchTheId) {
  // A PARAM_ACK's payload under the PARAM_SET id: CRC good, length wrong for the id.
  Bytes raw = {
      WMR_LINK_VERSION, WMR_MSG_PARAM_SET, 0, WMR_LEN_PARAM_ACK, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  const std::uint16_t crc = wmr_crc16(raw.data(), raw.size());
  raw.push_back(static_cast<std::uint8_t>(crc >> 8));
  raw.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  Bytes wire(WMR_LINK_MAX_ENCODED);
  const std::size_t k = wmr_cobs_encode(raw.data(), raw.size(), wire.data() + 1, wire.size() - 2);
  wire.resize(k + 2);
  wire[0] = 0;
  wire[k + 1] = 0;
  StreamDecoder d;
  EXPECT_TRUE(DecodeAll(wire, d).empty());
  EXPECT_EQ(d.counters().length_errors, 1u);
}

}  // namespace
}  // namespace wmr::serial::test

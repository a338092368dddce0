// Known-answer vectors for the two primitives of the framing: CRC-16/CCITT-FALSE and COBS.
#include <gtest/gtest.h>

#include <cstdint>
#include <string_view>
#include <vector>

#include "wmr_link.h"

namespace {

using Bytes = std::vector<std::uint8_t>;

std::uint16_t Crc(std::string_view s) {
  return wmr_crc16(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

TEST(Crc16, CatalogueCheckValue) {
  // The check value of CRC-16/CCITT-FALSE (alias CRC-16/IBM-3740) in the CRC catalogue.
  EXPECT_EQ(Crc("123456789"), 0x29B1);
  EXPECT_EQ(Crc("123456789"), WMR_CRC16_CHECK);
}

TEST(Crc16, MoreKnownAnswers) {
  EXPECT_EQ(Crc(""), 0xFFFF);  // nothing processed: the init value (xorout is 0)
  EXPECT_EQ(Crc("A"), 0xB915);
  const std::uint8_t zero = 0x00;
  EXPECT_EQ(wmr_crc16(&zero, 1), 0xE1F0);
  Bytes all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(i);
  EXPECT_EQ(wmr_crc16(all.data(), all.size()), 0x3FBD);
}

TEST(Crc16, IncrementalEqualsOneShot) {
  const std::string_view s = "123456789";
  std::uint16_t crc = WMR_CRC16_INIT;
  for (char c : s) crc = wmr_crc16_update(crc, static_cast<std::uint8_t>(c));
  EXPECT_EQ(crc, 0x29B1);
}

TEST(Crc16, AppendedMsbFirstGivesZeroResidue) {
  // What the receiver relies on: CRC over frame || crc(frame) (MSB first) is 0.
  Bytes b = {'1', '2', '3', '4', '5', '6', '7', '8', '9', 0x29, 0xB1};
  EXPECT_EQ(wmr_crc16(b.data(), b.size()), 0);
}

Bytes Encode(const Bytes& in) {
  Bytes out(WMR_LINK_COBS_MAX_ENCODED(in.size()) + 4, 0xEE);
  const std::size_t n = wmr_cobs_encode(in.data(), in.size(), out.data(), out.size());
  EXPECT_GT(n, 0u);
  EXPECT_LE(n, WMR_LINK_COBS_MAX_ENCODED(in.size()));
  out.resize(n);
  return out;
}

Bytes Decode(const Bytes& in) {
  Bytes out(in.size() + 4);
  const std::size_t n = wmr_cobs_decode(in.data(), in.size(), out.data(), out.size());
  EXPECT_NE(n, WMR_COBS_ERROR);
  out.resize(n == WMR_COBS_ERROR ? 0 : n);
  return out;
}

Bytes Range(int first, int last) {  // inclusive
  Bytes b;
  for (int v = first; v <= last; ++v) b.push_back(static_cast<std::uint8_t>(v));
  return b;
}

Bytes Cat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct CobsVector {
  const char* name;
  Bytes raw;
  Bytes encoded;
};

TEST(Cobs, KnownVectorsBothWays) {
  const std::vector<CobsVector> vectors = {
      {"empty", {}, {0x01}},
      {"single zero", {0x00}, {0x01, 0x01}},
      {"two zeros", {0x00, 0x00}, {0x01, 0x01, 0x01}},
      {"zero inside", {0x11, 0x22, 0x00, 0x33}, {0x03, 0x11, 0x22, 0x02, 0x33}},
      {"no zero", {0x11, 0x22, 0x33, 0x44}, {0x05, 0x11, 0x22, 0x33, 0x44}},
      {"trailing zeros", {0x11, 0x00, 0x00, 0x00}, {0x02, 0x11, 0x01, 0x01, 0x01}},
      // 254 non-zero bytes fill exactly one block: no extra 0x01 block after it.
      {"254-byte run", Range(0x01, 0xFE), Cat({0xFF}, Range(0x01, 0xFE))},
      {"zero then 254-byte run", Cat({0x00}, Range(0x01, 0xFE)),
       Cat({0x01, 0xFF}, Range(0x01, 0xFE))},
      // 255 non-zero bytes: a full block, then a block of one.
      {"255-byte run", Range(0x01, 0xFF), Cat(Cat({0xFF}, Range(0x01, 0xFE)), {0x02, 0xFF})},
      {"254-byte run then zero", Cat(Range(0x02, 0xFF), {0x00}),
       Cat(Cat({0xFF}, Range(0x02, 0xFF)), {0x01, 0x01})},
      {"253-byte run, zero, one", Cat(Range(0x03, 0xFF), {0x00, 0x01}),
       Cat(Cat({0xFE}, Range(0x03, 0xFF)), {0x02, 0x01})},
  };
  for (const CobsVector& v : vectors) {
    SCOPED_TRACE(v.name);
    EXPECT_EQ(Encode(v.raw), v.encoded);
    EXPECT_EQ(Decode(v.encoded), v.raw);
  }
}

TEST(Cobs, EncodedNeverContainsZero) {
  Bytes raw(600);
  for (std::size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<std::uint8_t>(i * 7 % 5);
  const Bytes enc = Encode(raw);
  for (std::uint8_t b : enc) EXPECT_NE(b, 0);
  EXPECT_EQ(Decode(enc), raw);
}

TEST(Cobs, DecodeRejectsMalformed) {
  std::uint8_t out[16];
  const Bytes zero_inside = {0x03, 0x11, 0x00};
  const Bytes truncated = {0x05, 0x11, 0x22};
  const Bytes zero_code = {0x00};
  EXPECT_EQ(wmr_cobs_decode(zero_inside.data(), zero_inside.size(), out, sizeof(out)),
            WMR_COBS_ERROR);
  EXPECT_EQ(wmr_cobs_decode(truncated.data(), truncated.size(), out, sizeof(out)), WMR_COBS_ERROR);
  EXPECT_EQ(wmr_cobs_decode(zero_code.data(), zero_code.size(), out, sizeof(out)), WMR_COBS_ERROR);
}

TEST(Cobs, RespectsCapacity) {
  const Bytes raw = {0x11, 0x22, 0x33};
  std::uint8_t out[3];  // needs 4
  EXPECT_EQ(wmr_cobs_encode(raw.data(), raw.size(), out, sizeof(out)), 0u);
  const Bytes enc = {0x04, 0x11, 0x22, 0x33};
  std::uint8_t small[2];
  EXPECT_EQ(wmr_cobs_decode(enc.data(), enc.size(), small, sizeof(small)), WMR_COBS_ERROR);
}

}  // namespace

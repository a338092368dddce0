#include "wmr/mcap/crc32.h"

#include <gtest/gtest.h>

#include <vector>

#include "wmr/mcap/records.h"

namespace wmr::mcap {
namespace {

TEST(Crc32, KnownAnswers) {
  // The CRC-32/ISO-HDLC check value, and two more from zlib's crc32().
  EXPECT_EQ(Crc32(AsBytes("123456789")), 0xCBF43926U);
  EXPECT_EQ(Crc32(AsBytes("")), 0x00000000U);
  EXPECT_EQ(Crc32(AsBytes("The quick brown fox jumps over the lazy dog")), 0x414FA339U);
  const std::vector<std::byte> zeros(32, std::byte{0});
  EXPECT_EQ(Crc32(zeros), 0x190A55ADU);
}

TEST(Crc32, ExtendEqualsWholeForEverySplit) {
  const auto text = AsBytes("MCAP chunk records, split anywhere");
  const std::uint32_t whole = Crc32(text);
  for (std::size_t split = 0; split <= text.size(); ++split) {
    EXPECT_EQ(Crc32Extend(Crc32(text.first(split)), text.subspan(split)), whole) << split;
  }
}

}  // namespace
}  // namespace wmr::mcap

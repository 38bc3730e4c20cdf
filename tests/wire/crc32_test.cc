#include "wire/crc32.h"

#include <cstring>
#include <vector>

#include <gtest/gtest.h>

namespace apprentice::wire {
namespace {

const uint8_t* u8(const char* s) { return reinterpret_cast<const uint8_t*>(s); }

TEST(LinkCrc32, StandardCheckValues) {
  EXPECT_EQ(crc32(u8("123456789"), 9), 0xCBF43926u);  // the CRC catalogue's check value
  EXPECT_EQ(crc32(nullptr, 0), 0x00000000u);
  EXPECT_EQ(crc32(u8("a"), 1), 0xE8B7BE43u);
  const char* fox = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(crc32(u8(fox), std::strlen(fox)), 0x414FA339u);
  std::vector<uint8_t> zeros(32, 0);
  EXPECT_EQ(crc32(zeros.data(), zeros.size()), 0x190A55ADu);
  std::vector<uint8_t> ones(32, 0xFF);
  EXPECT_EQ(crc32(ones.data(), ones.size()), 0xFF6CAB0Bu);
}

TEST(LinkCrc32, IncrementalEqualsOneShot) {
  const char* s = "123456789";
  for (size_t split = 0; split <= 9; ++split) {
    uint32_t c = crc32(u8(s), split);
    EXPECT_EQ(crc32(u8(s) + split, 9 - split, c), 0xCBF43926u) << "split at " << split;
  }
}

TEST(LinkCrc32, DetectsEverySingleBitFlip) {
  std::vector<uint8_t> data(64);
  for (size_t i = 0; i < data.size(); ++i) data[i] = uint8_t(i * 37 + 5);
  const uint32_t good = crc32(data.data(), data.size());
  for (size_t bit = 0; bit < data.size() * 8; ++bit) {
    data[bit / 8] ^= uint8_t(1u << (bit % 8));
    EXPECT_NE(crc32(data.data(), data.size()), good);
    data[bit / 8] ^= uint8_t(1u << (bit % 8));
  }
}

}  // namespace
}  // namespace apprentice::wire

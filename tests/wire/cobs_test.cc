// COBS against the examples on Wikipedia's "Consistent Overhead Byte Stuffing" page, plus
// round trips, bounds and malformed input.
#include "wire/cobs.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/wire/bytes.h"

namespace apprentice::wire {
namespace {

using testing::Bytes;

Bytes encode(const Bytes& in) {
  return testing::written(cobsMaxEncodedSize(in.size()),
                          [&](uint8_t* out, size_t cap) { return cobsEncode(in.data(), in.size(), out, cap); });
}

Bytes decode(const Bytes& in) {
  Bytes out(in.size() + 1);
  size_t n = cobsDecode(in.data(), in.size(), out.data(), out.size());
  out.resize(n);
  return out;
}

Bytes range(int from, int to_inclusive) {
  Bytes b;
  for (int v = from; v <= to_inclusive; ++v) b.push_back(uint8_t(v & 0xFF));
  return b;
}

Bytes cat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct Vector {
  Bytes raw, encoded;  // encoded without the 0x00 delimiter
};

std::vector<Vector> wikipediaVectors() {
  return {
      {{0x00}, {0x01, 0x01}},
      {{0x00, 0x00}, {0x01, 0x01, 0x01}},
      {{0x00, 0x11, 0x00}, {0x01, 0x02, 0x11, 0x01}},
      {{0x11, 0x22, 0x00, 0x33}, {0x03, 0x11, 0x22, 0x02, 0x33}},
      {{0x11, 0x22, 0x33, 0x44}, {0x05, 0x11, 0x22, 0x33, 0x44}},
      {{0x11, 0x00, 0x00, 0x00}, {0x02, 0x11, 0x01, 0x01, 0x01}},
      // 01 02 ... FE (254 bytes) -> FF 01 ... FE
      {range(0x01, 0xFE), cat({0xFF}, range(0x01, 0xFE))},
      // 00 01 ... FE (255 bytes) -> 01 FF 01 ... FE
      {range(0x00, 0xFE), cat({0x01, 0xFF}, range(0x01, 0xFE))},
      // 01 02 ... FF (255 bytes) -> FF 01 ... FE 02 FF
      {range(0x01, 0xFF), cat(cat({0xFF}, range(0x01, 0xFE)), {0x02, 0xFF})},
      // 02 03 ... FF 00 (255 bytes) -> FF 02 ... FF 01 01
      {cat(range(0x02, 0xFF), {0x00}), cat(cat({0xFF}, range(0x02, 0xFF)), {0x01, 0x01})},
      // 03 04 ... FF 00 01 (255 bytes) -> FE 03 ... FF 02 01
      {cat(range(0x03, 0xFF), {0x00, 0x01}), cat(cat({0xFE}, range(0x03, 0xFF)), {0x02, 0x01})},
  };
}

TEST(LinkCobs, WikipediaExamplesEncode) {
  int i = 0;
  for (const auto& v : wikipediaVectors()) EXPECT_EQ(encode(v.raw), v.encoded) << "example " << ++i;
}

TEST(LinkCobs, WikipediaExamplesDecode) {
  int i = 0;
  for (const auto& v : wikipediaVectors()) EXPECT_EQ(decode(v.encoded), v.raw) << "example " << ++i;
}

TEST(LinkCobs, AcceptsTheTrailingCodeVariantOfOtherEncoders) {
  // Some encoders end input that finishes with a full block with an extra 0x01.
  Bytes variant = cat(cat({0xFF}, range(0x01, 0xFE)), {0x01});
  EXPECT_EQ(decode(variant), range(0x01, 0xFE));
}

TEST(LinkCobs, EmptyInputEncodesToOneCodeByte) {
  uint8_t out[4];
  ASSERT_EQ(cobsEncode(nullptr, 0, out, sizeof(out)), 1u);
  EXPECT_EQ(out[0], 0x01);
}

TEST(LinkCobs, RandomRoundTripsAndWorstCaseBound) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    size_t n = rng() % 1200;
    Bytes in(n);
    int zero_pct = int(rng() % 101);
    for (auto& b : in) b = (int(rng() % 100) < zero_pct) ? 0 : uint8_t(1 + rng() % 255);
    Bytes enc = encode(in);
    EXPECT_LE(enc.size(), cobsMaxEncodedSize(n));
    for (uint8_t b : enc) ASSERT_NE(b, 0) << "COBS output must contain no zero";
    EXPECT_EQ(decode(enc), in) << "trial " << trial;
  }
}

TEST(LinkCobs, EncodeRefusesTooSmallBuffer) {
  Bytes in = range(1, 254);  // needs 255
  Bytes out(254);
  EXPECT_EQ(cobsEncode(in.data(), in.size(), out.data(), out.size()), 0u);
  out.resize(255);
  EXPECT_EQ(cobsEncode(in.data(), in.size(), out.data(), out.size()), 255u);
  Bytes zeros(10, 0);  // needs 11
  out.assign(10, 0xAA);
  EXPECT_EQ(cobsEncode(zeros.data(), zeros.size(), out.data(), out.size()), 0u);
  EXPECT_EQ(cobsEncode(zeros.data(), zeros.size(), out.data(), 0), 0u);
}

TEST(LinkCobs, DecodeRejectsMalformedAndOverflow) {
  uint8_t out[16];
  const uint8_t past_end[] = {0x05, 0x11, 0x22};
  EXPECT_EQ(cobsDecode(past_end, sizeof(past_end), out, sizeof(out)), 0u);
  const uint8_t zero_inside[] = {0x03, 0x11, 0x00};
  EXPECT_EQ(cobsDecode(zero_inside, sizeof(zero_inside), out, sizeof(out)), 0u);
  const uint8_t zero_code[] = {0x02, 0x11, 0x00, 0x01};
  EXPECT_EQ(cobsDecode(zero_code, sizeof(zero_code), out, sizeof(out)), 0u);
  EXPECT_EQ(cobsDecode(zero_code, 0, out, sizeof(out)), 0u);
  const uint8_t ok[] = {0x05, 0x11, 0x22, 0x33, 0x44};
  EXPECT_EQ(cobsDecode(ok, sizeof(ok), out, 3), 0u) << "overflow";
  EXPECT_EQ(cobsDecode(ok, sizeof(ok), out, 4), 4u);
  const uint8_t with_zero[] = {0x03, 0x11, 0x22, 0x02, 0x33};  // 11 22 00 33
  EXPECT_EQ(cobsDecode(with_zero, sizeof(with_zero), out, 3), 0u) << "overflow on the zero";
  EXPECT_EQ(cobsDecode(with_zero, sizeof(with_zero), out, 4), 4u);
}

}  // namespace
}  // namespace apprentice::wire

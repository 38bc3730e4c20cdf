// SHA-256 against FIPS 180-4's examples, HMAC-SHA-256 against RFC 4231's test cases.
#include "wire/sha256.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/wire/bytes.h"

namespace apprentice::wire {
namespace {

using testing::Bytes;

std::string hex(const uint8_t* p, size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s += d[p[i] >> 4];
    s += d[p[i] & 15];
  }
  return s;
}

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

std::string sha(const Bytes& m) {
  uint8_t out[kSha256Size];
  sha256(m.data(), m.size(), out);
  return hex(out, sizeof(out));
}

std::string mac(const Bytes& key, const Bytes& m) {
  uint8_t out[kSha256Size];
  hmacSha256(key.data(), key.size(), m.data(), m.size(), out);
  return hex(out, sizeof(out));
}

TEST(LinkSha256, MatchesTheFipsExamples) {
  EXPECT_EQ(sha(text("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha(text("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha(text("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(LinkSha256, AMillionAsFedInUnevenPiecesGiveTheOneDigest) {
  const Bytes piece(997, 'a');
  Sha256 s;
  size_t left = 1000000;
  while (left > 0) {
    const size_t n = left < piece.size() ? left : piece.size();
    s.update(piece.data(), n);
    left -= n;
  }
  uint8_t out[kSha256Size];
  s.finish(out);
  EXPECT_EQ(hex(out, sizeof(out)), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(LinkSha256, MessagesAroundTheBlockBoundaryAgreeWithOneByteAtATime) {
  for (size_t n : {55u, 56u, 63u, 64u, 65u, 119u, 120u, 128u}) {
    Bytes m(n);
    for (size_t i = 0; i < n; ++i) m[i] = uint8_t(i * 7 + 3);
    Sha256 s;
    for (uint8_t b : m) s.update(&b, 1);
    uint8_t out[kSha256Size];
    s.finish(out);
    EXPECT_EQ(hex(out, sizeof(out)), sha(m)) << n;
  }
}

TEST(LinkHmacSha256, MatchesRfc4231) {
  EXPECT_EQ(mac(Bytes(20, 0x0b), text("Hi There")),
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  EXPECT_EQ(mac(text("Jefe"), text("what do ya want for nothing?")),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  EXPECT_EQ(mac(Bytes(20, 0xaa), Bytes(50, 0xdd)),
            "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe");
  Bytes key4;
  for (int i = 1; i <= 25; ++i) key4.push_back(uint8_t(i));
  EXPECT_EQ(mac(key4, Bytes(50, 0xcd)),
            "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b");
  EXPECT_EQ(mac(Bytes(131, 0xaa), text("Test Using Larger Than Block-Size Key - Hash Key First")),
            "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54");
  EXPECT_EQ(mac(Bytes(131, 0xaa),
                text("This is a test using a larger than block-size key and a larger than block-size "
                     "data. The key needs to be hashed before being used by the HMAC algorithm.")),
            "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2");
}

TEST(LinkHmacSha256, OneKeyServesManyMessages) {
  const Bytes key = text("Jefe");
  HmacSha256 h(key.data(), key.size());
  for (int i = 0; i < 3; ++i) {
    const Bytes m = text("what do ya want for nothing?");
    h.update(m.data(), 10);
    h.update(m.data() + 10, m.size() - 10);
    uint8_t out[kSha256Size];
    h.finish(out);
    EXPECT_EQ(hex(out, sizeof(out)), "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  }
}

TEST(LinkHmacSha256, ConstantTimeCompareSeesEveryByte) {
  uint8_t a[16] = {}, b[16] = {};
  EXPECT_TRUE(equalConstantTime(a, b, 16));
  for (int i = 0; i < 16; ++i) {
    b[i] = 1;
    EXPECT_FALSE(equalConstantTime(a, b, 16)) << i;
    b[i] = 0;
  }
}

}  // namespace
}  // namespace apprentice::wire

// The authenticated payload: seal and open, a wrong key, altered bytes, the session key
// bound to both nonces, and the replay window.
#include "wire/link_auth.h"

#include <gtest/gtest.h>

#include <string.h>

#include "tests/wire/bytes.h"

namespace apprentice::wire {
namespace {

using testing::Bytes;

Bytes key(uint8_t fill, size_t n = 32) { return Bytes(n, fill); }

LinkKeys keys(const Bytes& psk) {
  LinkKeys k;
  EXPECT_TRUE(k.setPsk(psk.data(), psk.size()));
  return k;
}

Bytes seal(LinkKeys& k, KeyId id, Direction dir, const Bytes& env) {
  Bytes out(env.size() + kAuthOverhead);
  const size_t n = k.seal(id, dir, env.data(), env.size(), out.data(), out.size());
  EXPECT_EQ(n, out.size());
  return out;
}

AuthResult open(LinkKeys& k, Direction dir, const Bytes& p, Bytes* env = nullptr) {
  const uint8_t* e = nullptr;
  size_t n = 0;
  KeyId id{};
  const AuthResult r = k.open(dir, p.data(), p.size(), &e, &n, &id);
  if (r == AuthResult::kOk && env) *env = Bytes(e, e + n);
  return r;
}

const Bytes kEnvelope = {0x08, 0x01, 0x10, 0x00, 0x52, 0x02, 0x08, 0x01};

TEST(LinkAuth, APayloadSealedWithTheHelloKeyOpensUnderTheSameKeyAndStartsWithTheMarker) {
  LinkKeys host = keys(key(7)), fw = keys(key(7));
  const Bytes p = seal(host, KeyId::kHello, Direction::kHostToFirmware, kEnvelope);
  EXPECT_EQ(p[0], kAuthMarker);
  EXPECT_EQ(p[1], uint8_t(KeyId::kHello));
  Bytes env;
  ASSERT_EQ(open(fw, Direction::kHostToFirmware, p, &env), AuthResult::kOk);
  EXPECT_EQ(env, kEnvelope);
}

TEST(LinkAuth, AWrongKeyAnAlteredByteAndTheOtherDirectionAreRefused) {
  LinkKeys host = keys(key(7)), other = keys(key(8));
  const Bytes p = seal(host, KeyId::kHello, Direction::kHostToFirmware, kEnvelope);
  EXPECT_EQ(open(other, Direction::kHostToFirmware, p), AuthResult::kBadTag);
  EXPECT_EQ(open(host, Direction::kFirmwareToHost, p), AuthResult::kBadTag);
  for (size_t i = 1; i < p.size(); ++i) {
    Bytes bad = p;
    bad[i] ^= 0x10;
    EXPECT_NE(open(host, Direction::kHostToFirmware, bad), AuthResult::kOk) << "byte " << i;
  }
}

TEST(LinkAuth, PlainShortAndUnknownKeyIdPayloadsAreToldApart) {
  LinkKeys k = keys(key(1));
  EXPECT_EQ(open(k, Direction::kHostToFirmware, kEnvelope), AuthResult::kPlain);
  EXPECT_EQ(open(k, Direction::kHostToFirmware, Bytes{0x00, 0x01, 0x02}), AuthResult::kMalformed);
  Bytes p = seal(k, KeyId::kHello, Direction::kHostToFirmware, kEnvelope);
  p[1] = 9;
  EXPECT_EQ(open(k, Direction::kHostToFirmware, p), AuthResult::kMalformed);
}

TEST(LinkAuth, TheSessionKeyDependsOnBothNonces) {
  uint8_t hn[kNonceSize], fn[kNonceSize];
  memset(hn, 1, sizeof(hn));
  memset(fn, 2, sizeof(fn));
  LinkKeys host = keys(key(5)), fw = keys(key(5));
  EXPECT_EQ(open(fw, Direction::kHostToFirmware,
                 seal(host, KeyId::kHello, Direction::kHostToFirmware, kEnvelope)),
            AuthResult::kOk);
  // Without a session nothing is sealed or opened under the session key.
  EXPECT_EQ(host.seal(KeyId::kSession, Direction::kHostToFirmware, kEnvelope.data(), kEnvelope.size(),
                      Bytes(64).data(), 64),
            0u);
  host.startSession(hn, fn);
  fw.startSession(hn, fn);
  const Bytes p = seal(fw, KeyId::kSession, Direction::kFirmwareToHost, kEnvelope);
  EXPECT_EQ(open(host, Direction::kFirmwareToHost, p), AuthResult::kOk);
  fn[3] ^= 1;  // another session of the same host nonce
  host.startSession(hn, fn);
  EXPECT_EQ(open(host, Direction::kFirmwareToHost, p), AuthResult::kBadTag);
  host.endSession();
  EXPECT_EQ(open(host, Direction::kFirmwareToHost, p), AuthResult::kNoSession);
}

TEST(LinkAuth, KeysOutsideTheAcceptedLengthsAreRefused) {
  LinkKeys k;
  EXPECT_FALSE(k.setPsk(key(1, kLinkKeyMinSize - 1).data(), kLinkKeyMinSize - 1));
  EXPECT_FALSE(k.setPsk(key(1, kLinkKeyMaxSize + 1).data(), kLinkKeyMaxSize + 1));
  EXPECT_FALSE(k.hasPsk());
  EXPECT_TRUE(k.setPsk(key(1, kLinkKeyMinSize).data(), kLinkKeyMinSize));
  EXPECT_EQ(k.seal(KeyId::kHello, Direction::kHostToFirmware, kEnvelope.data(), kEnvelope.size(),
                   Bytes(4).data(), 4),
            0u);
}

TEST(LinkAuth, TheReplayWindowRefusesRepeatsAndOlderSeqs) {
  using V = ReplayWindow::Verdict;
  ReplayWindow w;
  EXPECT_EQ(w.check(0), V::kReplayed);
  for (uint32_t s : {1u, 2u, 3u, 5u}) {
    ASSERT_EQ(w.check(s), V::kFresh) << s;
    w.accept(s);
  }
  EXPECT_EQ(w.check(5), V::kReplayed);
  EXPECT_EQ(w.check(2), V::kReplayed);
  EXPECT_EQ(w.check(4), V::kReordered);  // skipped, then late: refused as out of order
  EXPECT_EQ(w.check(6), V::kFresh);
  w.accept(200);
  EXPECT_EQ(w.check(5), V::kReplayed);   // too old to remember: refused too
  EXPECT_EQ(w.check(199), V::kReordered);
  EXPECT_EQ(w.check(200), V::kReplayed);
}

}  // namespace
}  // namespace apprentice::wire

// The authenticated link at the firmware's session, over the fake byte link: the keyed
// handshake, refusals for a wrong key, a missing key and an unexpected one, replayed and
// reordered envelopes refused and counted, and a new peer losing the old session.
#include <gtest/gtest.h>
#include <pb_decode.h>
#include <pb_encode.h>

#include <cstring>
#include <vector>

#include "firmware/core/link_session.h"
#include "hal/fake/fake_hal.h"
#include "tests/firmware/switched_link.h"
#include "proto/schema_hash.h"
#include "wire/link_auth.h"

namespace apprentice::fw {
namespace {

using Bytes = std::vector<uint8_t>;

using testing::SwitchedLink;

const Bytes kKey(32, 0x5a);

/// A host that speaks the authenticated link by the text of docs/link.md, with wire's code.
struct AuthHost {
  wire::LinkKeys keys;
  uint8_t nonce[wire::kNonceSize];
  uint32_t seq = 0;
  wire::FrameDecoderN<wire::kMaxLinkPayload> decoder;
  struct Got {
    apprentice_link_Envelope env;
    bool authenticated;
  };
  std::vector<Got> received;

  explicit AuthHost(const Bytes& key, uint8_t nonce_fill = 0x11) {
    EXPECT_TRUE(keys.setPsk(key.data(), key.size()));
    std::memset(nonce, nonce_fill, sizeof(nonce));
  }
  /// env as a frame: sealed under the session key once there is a session, else the hello key;
  /// plain when plain is true.
  Bytes frame(apprentice_link_Envelope env, bool plain = false, uint32_t with_seq = 0) {
    env.seq = with_seq ? with_seq : ++seq;
    uint8_t body[wire::kMaxEnvelopeSize], sealed[wire::kMaxLinkPayload];
    pb_ostream_t os = pb_ostream_from_buffer(body, sizeof(body));
    EXPECT_TRUE(pb_encode(&os, apprentice_link_Envelope_fields, &env));
    const uint8_t* p = body;
    size_t n = os.bytes_written;
    if (!plain) {
      n = keys.seal(keys.hasSession() ? wire::KeyId::kSession : wire::KeyId::kHello,
                    wire::Direction::kHostToFirmware, body, n, sealed, sizeof(sealed));
      EXPECT_GT(n, 0u);
      p = sealed;
    }
    Bytes f(wire::kMaxAuthFrameSize);
    f.resize(wire::encodeFrame(p, n, f.data(), f.size()));
    return f;
  }
  void receive(const uint8_t* buf, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      if (decoder.push(buf[i]) != wire::FrameEvent::kFrame) continue;
      const uint8_t* p = decoder.payload();
      size_t pn = decoder.size();
      const bool authenticated = wire::isAuthenticated(p, pn);
      if (authenticated) {
        // A Hello under the session key brings the firmware's nonce that keys the session.
        apprentice_link_Envelope peek = apprentice_link_Envelope_init_zero;
        pb_istream_t is = pb_istream_from_buffer(p + 2, pn - wire::kAuthOverhead);
        if (pb_decode(&is, apprentice_link_Envelope_fields, &peek) &&
            peek.which_body == apprentice_link_Envelope_hello_tag && peek.body.hello.nonce.size == wire::kNonceSize)
          keys.startSession(nonce, peek.body.hello.nonce.bytes);
        wire::KeyId id{};
        if (keys.open(wire::Direction::kFirmwareToHost, p, pn, &p, &pn, &id) != wire::AuthResult::kOk) {
          ADD_FAILURE() << "a firmware frame did not authenticate";
          continue;
        }
      }
      apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
      pb_istream_t is = pb_istream_from_buffer(p, pn);
      if (pb_decode(&is, apprentice_link_Envelope_fields, &env)) received.push_back({env, authenticated});
    }
  }
  const Got* last(pb_size_t tag) const {
    for (auto it = received.rbegin(); it != received.rend(); ++it)
      if (it->env.which_body == tag) return &*it;
    return nullptr;
  }
};

apprentice_link_Envelope hello(const uint8_t* nonce) {
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_hello_tag;
  e.body.hello.protocol_version = proto::kProtocolVersion;
  e.body.hello.schema_hash = proto::kSchemaHash;
  if (nonce) {
    e.body.hello.nonce.size = wire::kNonceSize;
    std::memcpy(e.body.hello.nonce.bytes, nonce, wire::kNonceSize);
  }
  return e;
}

apprentice_link_Envelope statusRequest() {
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_status_request_tag;
  return e;
}

FirmwareConfig keyed(const Bytes& key) {
  FirmwareConfig c = defaultFirmwareConfig();
  std::memcpy(c.link_key, key.data(), key.size());
  c.link_key_size = uint8_t(key.size());
  return c;
}

struct AuthSessionTest : ::testing::Test {
  SwitchedLink link;
  hal::fake::FakeClock clock;
  hal::fake::FakeRandom random;
  LinkSession session{link, clock, keyed(kKey), "test-board", 0, &random};
  apprentice_link_Envelope rx{};

  void inject(const Bytes& f) { link.bytes.inject(f.data(), f.size()); }
  void deliver(AuthHost& host) {
    uint8_t buf[4096];
    size_t n;
    while ((n = link.bytes.drain(buf, sizeof(buf))) > 0) host.receive(buf, n);
  }
  /// Receives everything queued; Hellos are answered; returns the other envelopes' seqs.
  std::vector<uint32_t> serve(LinkSession& s) {
    std::vector<uint32_t> got;
    while (s.receive(rx)) {
      s.newPeer();
      if (rx.which_body == apprentice_link_Envelope_hello_tag) s.answerHello(rx.body.hello);
      else got.push_back(rx.seq);
    }
    s.newPeer();
    return got;
  }
  void handshake(AuthHost& host) {
    inject(host.frame(hello(host.nonce)));
    serve(session);
    deliver(host);
    ASSERT_TRUE(session.handshaken());
    ASSERT_TRUE(host.keys.hasSession());
  }
};

TEST_F(AuthSessionTest, TheKeyedHandshakeStartsASessionUnderBothNonces) {
  AuthHost host(kKey);
  handshake(host);
  const auto* h = host.last(apprentice_link_Envelope_hello_tag);
  ASSERT_NE(h, nullptr);
  EXPECT_TRUE(h->authenticated);
  EXPECT_TRUE(h->env.body.hello.accepted);
  EXPECT_EQ(h->env.body.hello.nonce.size, wire::kNonceSize);
  // Commands now come and go under the session key.
  inject(host.frame(statusRequest()));
  EXPECT_EQ(serve(session).size(), 1u);
  session.ack(host.seq, apprentice_link_Result_RESULT_OK, "");
  deliver(host);
  const auto* ack = host.last(apprentice_link_Envelope_command_ack_tag);
  ASSERT_NE(ack, nullptr);
  EXPECT_TRUE(ack->authenticated);
  EXPECT_EQ(session.counters().auth_failed + session.counters().auth_missing, 0u);
}

TEST_F(AuthSessionTest, ARepeatedHelloKeepsTheSessionAndANewNonceStartsAnother) {
  AuthHost host(kKey);
  handshake(host);
  uint8_t first[wire::kNonceSize];
  std::memcpy(first, host.last(apprentice_link_Envelope_hello_tag)->env.body.hello.nonce.bytes, sizeof(first));
  inject(host.frame(hello(host.nonce)));  // the host's 0.5 s repeat
  serve(session);
  deliver(host);
  EXPECT_EQ(std::memcmp(host.last(apprentice_link_Envelope_hello_tag)->env.body.hello.nonce.bytes, first,
                        sizeof(first)),
            0);
  AuthHost next(kKey, 0x22);
  next.seq = 100;
  inject(next.frame(hello(next.nonce)));
  serve(session);
  deliver(next);
  ASSERT_TRUE(next.keys.hasSession());
  EXPECT_NE(std::memcmp(next.last(apprentice_link_Envelope_hello_tag)->env.body.hello.nonce.bytes, first,
                        sizeof(first)),
            0);
  // The first host's session is over: its frames no longer authenticate.
  inject(host.frame(statusRequest()));
  EXPECT_TRUE(serve(session).empty());
  EXPECT_EQ(session.counters().auth_failed, 1u);
}

TEST_F(AuthSessionTest, AWrongKeyIsRefusedInPlainWithAReasonAndCounted) {
  AuthHost intruder(Bytes(32, 0x77));
  inject(intruder.frame(hello(intruder.nonce)));
  serve(session);
  deliver(intruder);
  EXPECT_FALSE(session.handshaken());
  EXPECT_EQ(session.counters().auth_failed, 1u);
  const auto* r = intruder.last(apprentice_link_Envelope_hello_tag);
  ASSERT_NE(r, nullptr);
  EXPECT_FALSE(r->authenticated);
  EXPECT_FALSE(r->env.body.hello.accepted);
  EXPECT_NE(std::strstr(r->env.body.hello.reason, "key is not this firmware's"), nullptr) << r->env.body.hello.reason;
}

TEST_F(AuthSessionTest, APlainHostIsToldToBringAKeyAndRefusalsAreRateLimited) {
  AuthHost plain(kKey);
  for (int i = 0; i < 5; ++i) inject(plain.frame(hello(nullptr), /*plain=*/true));
  serve(session);
  deliver(plain);
  EXPECT_EQ(session.counters().auth_missing, 5u);
  ASSERT_EQ(plain.received.size(), 1u) << "one refusal per 250 ms of firmware time";
  EXPECT_NE(std::strstr(plain.received[0].env.body.hello.reason, "requires an authenticated link"), nullptr);
  clock.now_us += LinkSession::kRefusalPeriod_us;
  inject(plain.frame(statusRequest(), true));
  serve(session);
  deliver(plain);
  EXPECT_EQ(plain.received.size(), 2u);
}

TEST_F(AuthSessionTest, AnAuthenticatedHelloWithoutANonceOrWithoutARandomSourceIsRefused) {
  AuthHost host(kKey);
  inject(host.frame(hello(nullptr)));
  serve(session);
  deliver(host);
  EXPECT_FALSE(session.handshaken());
  EXPECT_NE(std::strstr(host.last(apprentice_link_Envelope_hello_tag)->env.body.hello.reason, "16-byte nonce"),
            nullptr);
  random.fail = true;
  inject(host.frame(hello(host.nonce)));
  serve(session);
  deliver(host);
  EXPECT_FALSE(session.handshaken());
  EXPECT_NE(std::strstr(host.last(apprentice_link_Envelope_hello_tag)->env.body.hello.reason, "random source"),
            nullptr);
}

TEST_F(AuthSessionTest, AReplayedAndAReorderedEnvelopeAreRefusedAndCounted) {
  AuthHost host(kKey);
  handshake(host);
  const Bytes first = host.frame(statusRequest());
  inject(first);
  EXPECT_EQ(serve(session).size(), 1u);
  inject(first);  // the same bytes again
  EXPECT_TRUE(serve(session).empty());
  EXPECT_EQ(session.counters().replayed, 1u);
  const uint32_t last = host.seq;
  const Bytes later = host.frame(statusRequest(), false, last + 2);
  const Bytes earlier = host.frame(statusRequest(), false, last + 1);
  inject(later);
  inject(earlier);  // arrives after a newer one
  EXPECT_EQ(serve(session), std::vector<uint32_t>{last + 2});
  EXPECT_EQ(session.counters().reordered, 1u);
}

TEST_F(AuthSessionTest, ANewPeerLosesTheOldSession) {
  AuthHost host(kKey);
  handshake(host);
  link.peer = false;
  serve(session);
  link.peer = true;
  inject(host.frame(statusRequest()));
  EXPECT_TRUE(serve(session).empty());
  EXPECT_FALSE(session.handshaken());
  EXPECT_EQ(session.counters().auth_failed, 1u);
}

TEST(AuthSessionWithoutKey, AnAuthenticatedHelloIsRefusedInPlainAndCounted) {
  SwitchedLink link;
  hal::fake::FakeClock clock;
  LinkSession session{link, clock, defaultFirmwareConfig(), "test-board", 0};
  AuthHost host(kKey);
  const Bytes f = host.frame(hello(host.nonce));
  link.bytes.inject(f.data(), f.size());
  apprentice_link_Envelope rx{};
  EXPECT_FALSE(session.receive(rx));
  EXPECT_EQ(session.counters().auth_unexpected, 1u);
  uint8_t buf[1024];
  host.receive(buf, link.bytes.drain(buf, sizeof(buf)));
  ASSERT_EQ(host.received.size(), 1u);
  EXPECT_FALSE(host.received[0].env.body.hello.accepted);
  EXPECT_NE(std::strstr(host.received[0].env.body.hello.reason, "has no link key"), nullptr);
}

}  // namespace
}  // namespace apprentice::fw

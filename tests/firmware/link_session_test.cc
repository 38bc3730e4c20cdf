// The link session on its own, over the fake byte link: the Hello handshake, a new peer
// having to say Hello again, the watchdog's silence in firmware time, and faults only to a
// handshaken peer.
#include "firmware/core/link_session.h"

#include <gtest/gtest.h>

#include <cstring>

#include "hal/fake/fake_hal.h"
#include "tests/firmware/switched_link.h"
#include "proto/schema_hash.h"
#include "tests/firmware/host_peer.h"

namespace apprentice::fw {
namespace {

using testing::SwitchedLink;

struct SessionTest : ::testing::Test {
  SwitchedLink link;
  hal::fake::FakeClock clock;
  LinkSession session{link, clock, defaultFirmwareConfig(), "test-board", 0b101};
  testing::HostPeer host;
  apprentice_link_Envelope rx{};

  void toFirmware(apprentice_link_Envelope e) {
    const auto f = host.frame(e);
    link.bytes.inject(f.data(), f.size());
  }
  void fromFirmware() {
    uint8_t buf[4096];
    size_t n;
    while ((n = link.bytes.drain(buf, sizeof(buf))) > 0) host.receive(buf, n);
  }
  apprentice_link_Envelope hello(uint32_t schema_hash = proto::kSchemaHash) {
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_hello_tag;
    e.body.hello.protocol_version = proto::kProtocolVersion;
    e.body.hello.schema_hash = schema_hash;
    return e;
  }
};

TEST_F(SessionTest, HelloIsAnsweredAndAMismatchedSchemaRefused) {
  toFirmware(hello(proto::kSchemaHash ^ 1));
  ASSERT_TRUE(session.receive(rx));
  EXPECT_TRUE(session.newPeer());
  EXPECT_FALSE(session.newPeer());  // once per peer
  EXPECT_FALSE(session.answerHello(rx.body.hello));
  fromFirmware();
  const auto* refused = host.last(apprentice_link_Envelope_hello_tag);
  ASSERT_NE(refused, nullptr);
  EXPECT_FALSE(refused->body.hello.accepted);
  EXPECT_NE(std::strstr(refused->body.hello.reason, "schema hash differs"), nullptr);
  EXPECT_FALSE(session.handshaken());
  toFirmware(hello());
  ASSERT_TRUE(session.receive(rx));
  EXPECT_TRUE(session.answerHello(rx.body.hello));
  fromFirmware();
  const auto* ok = host.last(apprentice_link_Envelope_hello_tag);
  EXPECT_TRUE(ok->body.hello.accepted);
  EXPECT_STREQ(ok->body.hello.board, "test-board");
  EXPECT_EQ(ok->body.hello.devices, 0b101u);
  EXPECT_EQ(ok->body.hello.schema_hash, proto::kSchemaHash);
  EXPECT_TRUE(session.handshaken());
}

TEST_F(SessionTest, ANewPeerMustSayHelloAgain) {
  toFirmware(hello());
  ASSERT_TRUE(session.receive(rx));
  session.newPeer();
  ASSERT_TRUE(session.answerHello(rx.body.hello));
  link.peer = false;
  EXPECT_FALSE(session.receive(rx));
  link.peer = true;
  apprentice_link_Envelope hb = apprentice_link_Envelope_init_zero;
  hb.which_body = apprentice_link_Envelope_heartbeat_tag;
  toFirmware(hb);
  ASSERT_TRUE(session.receive(rx));
  EXPECT_TRUE(session.newPeer());
  EXPECT_FALSE(session.handshaken());
}

TEST_F(SessionTest, SilenceIsFirmwareTimeSinceTheLastEnvelope) {
  clock.now_us = 1000;
  session.start();
  clock.now_us = 251000;
  EXPECT_EQ(session.silence_us(), 250000u);
  apprentice_link_Envelope hb = apprentice_link_Envelope_init_zero;
  hb.which_body = apprentice_link_Envelope_heartbeat_tag;
  toFirmware(hb);
  ASSERT_TRUE(session.receive(rx));
  EXPECT_EQ(session.silence_us(), 0u);
  clock.now_us += 20000;
  EXPECT_FALSE(session.receive(rx));  // nothing new: the silence goes on
  EXPECT_EQ(session.silence_us(), 20000u);
}

TEST_F(SessionTest, FaultsGoOnlyToAHandshakenPeer) {
  session.sendFault(apprentice_link_FaultCode_FAULT_HAL, 0, 0.0, "before hello");
  fromFirmware();
  EXPECT_EQ(host.count(apprentice_link_Envelope_fault_tag), 0u);
  toFirmware(hello());
  ASSERT_TRUE(session.receive(rx));
  ASSERT_TRUE(session.answerHello(rx.body.hello));
  clock.now_us = 77;
  session.sendFault(apprentice_link_FaultCode_FAULT_TRACKING, 3, 0.5, "a detail longer than the bound of sixty-four characters, which is cut");
  fromFirmware();
  const auto* f = host.last(apprentice_link_Envelope_fault_tag);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->body.fault.code, apprentice_link_FaultCode_FAULT_TRACKING);
  EXPECT_EQ(f->body.fault.joint, 3u);
  EXPECT_EQ(f->body.fault.time_us, 77u);
  EXPECT_EQ(std::strlen(f->body.fault.detail), sizeof(f->body.fault.detail) - 1);
}

}  // namespace
}  // namespace apprentice::fw

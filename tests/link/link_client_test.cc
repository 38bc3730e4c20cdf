// LinkClient against a small fake firmware: a thread that runs LinkEndpoint over a
// TcpServerByteLink (or a PtyByteLink) at a 1 ms tick, answers Hello, acks commands, streams
// telemetry and counts heartbeats. Covers the handshake both ways (including schema
// mismatch), command acks, status, telemetry waits and recording, and host-side counters.
#include "host/link/link_client.h"

#include <atomic>
#include <cstring>
#include <mutex>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pb_encode.h>

#include "firmware/link/endpoint.h"
#include "common/error.h"
#include "proto/schema_hash.h"
#include "sim/link/open_firmware_link.h"
#include "tests/link/test_util.h"

namespace apprentice::link {
namespace {

using ::testing::HasSubstr;
using testing::waitFor;

/// The firmware's byte link with a hand in it: it can hold back the next frame written and
/// let it go later (a reordered frame), or write the last frame again (a replayed one).
class MeddlingLink final : public hal::ByteLink {
 public:
  explicit MeddlingLink(hal::ByteLink& inner) : inner_(inner) {}
  size_t read(uint8_t* buf, size_t max) override { return inner_.read(buf, max); }
  size_t writable() const override { return inner_.writable(); }
  bool connected() const override { return inner_.connected(); }
  size_t write(const uint8_t* buf, size_t n) override {
    last_.assign(buf, buf + n);
    if (hold_next) {
      hold_next = false;
      held_ = last_;
      return n;
    }
    return inner_.write(buf, n);
  }
  void replayLast() { inner_.write(last_.data(), last_.size()); }
  void releaseHeld() { inner_.write(held_.data(), held_.size()); }
  bool hold_next = false;

 private:
  hal::ByteLink& inner_;
  std::vector<uint8_t> last_, held_;
};

class FakeFirmware {
 public:
  explicit FakeFirmware(const std::string& spec = "tcp://127.0.0.1:0",
                        uint32_t claim_hash = proto::kSchemaHash, bool answer_hello = true,
                        const std::vector<uint8_t>& key = {})
      : link_(sim::openFirmwareLink(spec)), meddle_(*link_), ep_(meddle_), claim_hash_(claim_hash),
        answer_hello_(answer_hello) {
    if (!key.empty()) ep_.setKey(key.data(), key.size());
    thread_ = std::thread([this] { loop(); });
  }
  ~FakeFirmware() {
    stop_ = true;
    thread_.join();
  }
  std::string url() const { return link_->url(); }

  std::atomic<int> heartbeats{0};
  std::atomic<int> hellos{0};
  std::atomic<int> commands{0};
  /// Commands to leave unanswered (as if lost), and retries seen (retry_of set).
  std::atomic<int> drop_commands{0}, retries{0};
  std::atomic<uint32_t> last_retry_of{0};
  std::atomic<bool> handshaken{false};
  /// Raw bytes to write to the link from the firmware thread (garbage injection).
  /// What the meddling link does, from the firmware thread at its next tick.
  std::atomic<bool> replay_last{false}, hold_next{false}, release_held{false};
  void injectRaw(const std::string& bytes) {
    std::lock_guard<std::mutex> lock(mu_);
    raw_ += bytes;
  }
  /// Skip this many seq numbers before the next telemetry frame (frames "lost").
  std::atomic<int> skip_seq{0};
  apprentice_link_LinkCounters countersSnapshot() {
    std::lock_guard<std::mutex> lock(mu_);
    return counters_;
  }

 private:
  void reply(apprentice_link_Envelope& env) { ep_.send(env); }

  void ack(uint32_t seq, apprentice_link_Result r, const char* detail = "") {
    apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
    env.which_body = apprentice_link_Envelope_command_ack_tag;
    env.body.command_ack.command_seq = seq;
    env.body.command_ack.result = r;
    std::strncpy(env.body.command_ack.detail, detail, sizeof(env.body.command_ack.detail) - 1);
    reply(env);
  }

  void handle(const apprentice_link_Envelope& in) {
    switch (in.which_body) {
      case apprentice_link_Envelope_hello_tag: {
        ++hellos;
        if (!answer_hello_) return;
        apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
        env.which_body = apprentice_link_Envelope_hello_tag;
        auto& h = env.body.hello;
        h.protocol_version = proto::kProtocolVersion;
        h.schema_hash = claim_hash_;
        std::strcpy(h.board, "fake-fw");
        const bool match = in.body.hello.protocol_version == proto::kProtocolVersion &&
                           in.body.hello.schema_hash == claim_hash_;
        h.accepted = match;
        if (!match) std::strcpy(h.reason, "schema hash mismatch");
        if (ep_.requiresAuthentication()) {
          uint8_t fw_nonce[wire::kNonceSize];
          std::memset(fw_nonce, 0x42, sizeof(fw_nonce));
          ep_.startSession(in.body.hello.nonce.bytes, fw_nonce);
          h.nonce.size = wire::kNonceSize;
          std::memcpy(h.nonce.bytes, fw_nonce, sizeof(fw_nonce));
        }
        handshaken = match;
        reply(env);
        return;
      }
      case apprentice_link_Envelope_heartbeat_tag: ++heartbeats; return;
      case apprentice_link_Envelope_status_request_tag: {
        apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
        env.which_body = apprentice_link_Envelope_status_tag;
        env.body.status.time_us = time_us_;
        env.body.status.handshaken = handshaken;
        env.body.status.has_link = true;
        env.body.status.link = ep_.counters();
        reply(env);
        return;
      }
      default: break;
    }
    ++commands;
    if (in.retry_of != 0) {
      ++retries;
      last_retry_of = in.retry_of;
    }
    const uint32_t id = in.retry_of != 0 ? in.retry_of : in.seq;  // a command is its first try's seq
    if (drop_commands > 0) {  // "lost": no ack
      --drop_commands;
      return;
    }
    if (!handshaken) {
      ep_.countNotHandshaken();
      ack(id, apprentice_link_Result_RESULT_NOT_HANDSHAKEN, "send Hello first");
      return;
    }
    if (in.which_body == apprentice_link_Envelope_joint_move_tag &&
        in.body.joint_move.position_rad_count != 6) {
      ack(id, apprentice_link_Result_RESULT_INVALID, "position_rad needs 6 values");
      return;
    }
    if (in.which_body == apprentice_link_Envelope_telemetry_config_tag)
      telemetry_hz_ = in.body.telemetry_config.telemetry_hz;
    ack(id, apprentice_link_Result_RESULT_OK);
  }

  void loop() {
    while (!stop_) {
      apprentice_link_Envelope in;
      while (ep_.poll(in)) handle(in);
      time_us_ += 1000;
      if (telemetry_hz_ > 0) {
        for (int s = skip_seq.exchange(0); s > 0; --s) {
          // Envelope with a body over its bound: encoding fails, the seq is used: a gap.
          apprentice_link_Envelope bad = apprentice_link_Envelope_init_zero;
          bad.which_body = apprentice_link_Envelope_joint_move_tag;
          bad.body.joint_move.position_rad_count = 99;
          ep_.send(bad);
        }
        apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
        env.which_body = apprentice_link_Envelope_telemetry_tag;
        env.body.telemetry.time_us = time_us_;
        env.body.telemetry.position_rad_count = 6;
        env.body.telemetry.position_rad[0] = float(time_us_ * 1e-6);
        reply(env);
      }
      if (replay_last.exchange(false)) meddle_.replayLast();
      if (hold_next.exchange(false)) meddle_.hold_next = true;
      if (release_held.exchange(false)) meddle_.releaseHeld();
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (!raw_.empty() && link_->writable() >= raw_.size()) {
          link_->write(reinterpret_cast<const uint8_t*>(raw_.data()), raw_.size());
          raw_.clear();
        }
        counters_ = ep_.counters();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));  // the 1 kHz tick
    }
  }

  std::unique_ptr<sim::SimByteLink> link_;
  MeddlingLink meddle_;
  fw::LinkEndpoint ep_;
  uint32_t claim_hash_;
  bool answer_hello_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  uint64_t time_us_ = 0;
  uint32_t telemetry_hz_ = 0;
  std::mutex mu_;
  std::string raw_;
  apprentice_link_LinkCounters counters_ = apprentice_link_LinkCounters_init_zero;
};

Envelope jointMove(int n) {
  Envelope env;
  for (int i = 0; i < n; ++i) env.mutable_joint_move()->add_position_rad(0.1f * i);
  return env;
}

TEST(LinkClient, HandshakeAndCommandAcks) {
  FakeFirmware fw;
  LinkClient client;
  Hello h = client.open(fw.url());
  EXPECT_EQ(h.board(), "fake-fw");
  EXPECT_TRUE(h.accepted());
  EXPECT_TRUE(client.handshaken());
  EXPECT_TRUE(client.connected());

  CommandAck ok = client.command(jointMove(6));
  EXPECT_EQ(ok.result(), RESULT_OK);
  CommandAck bad = client.command(jointMove(3));
  EXPECT_EQ(bad.result(), RESULT_INVALID);
  EXPECT_EQ(bad.detail(), "position_rad needs 6 values");
  EXPECT_GT(bad.command_seq(), ok.command_seq());
  // Many commands from two threads at once: each waits for its own ack.
  std::atomic<int> oks{0};
  auto worker = [&] {
    for (int i = 0; i < 25; ++i)
      if (client.command(jointMove(6)).result() == RESULT_OK) ++oks;
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  EXPECT_EQ(oks.load(), 50);
  EXPECT_EQ(fw.commands.load(), 52);
}

TEST(LinkClient, HeartbeatsFlowAfterHello) {
  FakeFirmware fw;
  LinkClient client;
  client.open(fw.url());
  EXPECT_TRUE(waitFor([&] { return fw.heartbeats.load() >= 5; }));
  EXPECT_EQ(fw.hellos.load(), 1);
}

TEST(LinkClient, CommandBeforeHelloIsRefusedByFirmware) {
  FakeFirmware fw;
  LinkClient client;
  client.connect(fw.url());
  CommandAck ack = client.command(jointMove(6));
  EXPECT_EQ(ack.result(), RESULT_NOT_HANDSHAKEN);
  EXPECT_TRUE(waitFor([&] { return fw.countersSnapshot().not_handshaken == 1; }));
}

TEST(LinkClient, FirmwareWithAnotherSchemaIsRefusedNamingBothHashes) {
  const uint32_t other = proto::kSchemaHash ^ 0x00ff00ffu;
  FakeFirmware fw("tcp://127.0.0.1:0", other);
  LinkClient client;
  char ours[16], theirs[16];
  std::snprintf(ours, sizeof(ours), "0x%08x", proto::kSchemaHash);
  std::snprintf(theirs, sizeof(theirs), "0x%08x", other);
  try {
    client.open(fw.url());
    FAIL() << "a schema mismatch must be refused";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(ours));
    EXPECT_THAT(e.what(), HasSubstr(theirs));
    EXPECT_THAT(e.what(), HasSubstr("fake-fw"));
  }
  EXPECT_FALSE(client.handshaken());
  EXPECT_FALSE(fw.handshaken.load()) << "the firmware refused too";
}

TEST(LinkClient, HostWithAnotherSchemaIsRefusedByTheFirmware) {
  FakeFirmware fw;
  LinkClientOptions opt;
  opt.schema_hash = proto::kSchemaHash + 1;
  LinkClient client(opt);
  // The firmware answers with its own (different) hash: the host reports the mismatch.
  EXPECT_THAT([&] { client.open(fw.url()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("schema hash")));
  EXPECT_FALSE(fw.handshaken.load());
  // And the firmware keeps refusing commands from it.
  EXPECT_EQ(client.command(jointMove(6)).result(), RESULT_NOT_HANDSHAKEN);
}

TEST(LinkClient, HelloTimeoutIsAClearError) {
  FakeFirmware fw("tcp://127.0.0.1:0", proto::kSchemaHash, /*answer_hello=*/false);
  LinkClientOptions opt;
  opt.hello_timeout_s = 1.2;
  LinkClient client(opt);
  EXPECT_THAT([&] { client.open(fw.url()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("no Hello from the firmware")));
  EXPECT_GE(fw.hellos.load(), 2) << "Hello is repeated until answered";
}

TEST(LinkClient, StatusTelemetryWaitAndRecording) {
  FakeFirmware fw;
  LinkClient client;
  client.open(fw.url());
  Status st = client.status();
  EXPECT_TRUE(st.handshaken());
  EXPECT_GE(st.link().frames_ok(), 1u);

  Envelope cfg;
  cfg.mutable_telemetry_config()->set_telemetry_hz(1000);
  client.startRecording();
  ASSERT_EQ(client.command(cfg).result(), RESULT_OK);
  // Wait for firmware time to pass 50 ms after now.
  const uint64_t start_us = client.waitTelemetry([](const Telemetry&) { return true; }, 5.0)
                                .time_us();
  Telemetry t = client.waitTelemetry(
      [&](const Telemetry& m) { return m.time_us() >= start_us + 50000; }, 10.0,
      "firmware time + 50 ms");
  EXPECT_GE(t.time_us(), start_us + 50000);
  EXPECT_NEAR(t.position_rad(0), t.time_us() * 1e-6, 1e-3);
  ASSERT_TRUE(client.latestTelemetry().has_value());
  std::vector<Telemetry> rec = client.stopRecording();
  ASSERT_GE(rec.size(), 50u);
  for (size_t i = 1; i < rec.size(); ++i)
    ASSERT_EQ(rec[i].time_us(), rec[i - 1].time_us() + 1000) << "no telemetry lost at " << i;
  EXPECT_EQ(client.counters().seq_gaps, 0u);
  // A predicate that never holds times out with what it waited for.
  EXPECT_THAT([&] { client.waitTelemetry([](const Telemetry&) { return false; }, 0.3,
                                         "the impossible"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("the impossible")));
}

TEST(LinkClient, StreamsToSubscribersAndCountsLostAndBadFrames) {
  FakeFirmware fw;
  LinkClient client;
  client.open(fw.url());
  std::atomic<int> seen{0};
  int id = client.subscribe([&](const Envelope& e) {
    if (e.has_telemetry()) ++seen;
  });
  Envelope cfg;
  cfg.mutable_telemetry_config()->set_telemetry_hz(1000);
  ASSERT_EQ(client.command(cfg).result(), RESULT_OK);
  EXPECT_TRUE(waitFor([&] { return seen.load() >= 20; }));
  client.unsubscribe(id);
  // Garbage and a bad CRC from the firmware side are dropped and counted, not fatal.
  std::string garbage = std::string("\x05\x11\x00", 3) + std::string("\x01\x00", 2);
  std::string bad_crc = "\x06\x01\x02\x03\x04\x05";
  bad_crc.push_back('\0');
  fw.injectRaw(garbage + bad_crc);
  EXPECT_TRUE(waitFor([&] {
    HostLinkCounters c = client.counters();
    return c.bad_cobs == 1 && c.truncated == 1 && c.bad_crc == 1;
  }));
  fw.skip_seq = 3;
  EXPECT_TRUE(waitFor([&] { return client.counters().seq_gaps == 3; }));
  uint64_t before = client.counters().telemetry;
  EXPECT_TRUE(waitFor([&] { return client.counters().telemetry > before + 10; }))
      << "the link still works";
}

TEST(LinkClient, OverAPty) {
  FakeFirmware fw("serial:pty");
  LinkClient client;
  Hello h = client.open(fw.url());
  EXPECT_EQ(h.board(), "fake-fw");
  EXPECT_EQ(client.command(jointMove(6)).result(), RESULT_OK);
  Status st = client.status();
  EXPECT_TRUE(st.handshaken());
}

TEST(LinkClient, ConnectionLossFailsWaitersClearly) {
  auto fw = std::make_unique<FakeFirmware>();
  LinkClient client;
  client.open(fw->url());
  fw.reset();  // the firmware goes away
  EXPECT_TRUE(waitFor([&] { return !client.connected(); }));
  EXPECT_THAT([&] { client.command(jointMove(6), 5.0); },
              ::testing::ThrowsMessage<Error>(HasSubstr("closed by the other side")));
}

TEST(LinkClient, MisuseIsRejected) {
  LinkClient client;
  EXPECT_THROW(client.hello(), Error);
  EXPECT_THROW(client.send(jointMove(6)), Error);
  EXPECT_THAT([&] { client.connect("tcp://127.0.0.1"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("missing :PORT")));
  FakeFirmware fw;
  client.connect(fw.url());
  EXPECT_THROW(client.connect(fw.url()), Error);
  EXPECT_THROW(client.command(Envelope{}), Error);
  Envelope huge;
  huge.mutable_model_chunk()->set_data(std::string(1000, 'x'));
  EXPECT_THAT([&] { client.send(huge); },
              ::testing::ThrowsMessage<Error>(HasSubstr("over the firmware's bound")));
}

}  // namespace
}  // namespace apprentice::link

namespace apprentice::link {
namespace {

const std::vector<uint8_t> kKey(32, 0x3c);

TEST(LinkClient, ACommandWithoutAnAckIsSentAgainAsARetryOfItsFirstSeq) {
  FakeFirmware fw;
  LinkClientOptions o;
  o.retry_s = 0.05;
  LinkClient client(o);
  client.open(fw.url());
  fw.drop_commands = 2;
  const CommandAck a = client.command(jointMove(6), 5.0);
  EXPECT_EQ(a.result(), RESULT_OK);
  EXPECT_EQ(fw.retries.load(), 2);
  EXPECT_EQ(client.counters().retries, 2u);
  EXPECT_EQ(a.command_seq(), fw.last_retry_of.load()) << "answered under the first try's seq";
}

TEST(LinkClient, WithoutRetriesALostCommandTimesOutNamingItsTries) {
  FakeFirmware fw;
  LinkClientOptions o;
  o.retry_s = 0;
  LinkClient client(o);
  client.open(fw.url());
  fw.drop_commands = 1;
  EXPECT_THAT([&] { client.command(jointMove(6), 0.3); },
              ::testing::ThrowsMessage<Error>(HasSubstr("sent 1 times")));
}

LinkClientOptions keyed(const std::vector<uint8_t>& key) {
  LinkClientOptions o;
  o.link_key = key;
  return o;
}

TEST(LinkClientAuthenticated, HandshakeCommandsAndTelemetryUnderTheSessionKey) {
  FakeFirmware fw("tcp://127.0.0.1:0", proto::kSchemaHash, true, kKey);
  LinkClient client(keyed(kKey));
  EXPECT_TRUE(client.open(fw.url()).accepted());
  EXPECT_EQ(client.command(jointMove(6)).result(), RESULT_OK);
  Envelope tc;
  tc.mutable_telemetry_config()->set_telemetry_hz(1000);
  ASSERT_EQ(client.command(tc).result(), RESULT_OK);
  client.waitTelemetry([](const Telemetry&) { return true; }, 5.0);
  const Status st = client.status();
  EXPECT_EQ(st.link().auth_failed() + st.link().auth_missing() + st.link().replayed(), 0u);
  const HostLinkCounters c = client.counters();
  EXPECT_EQ(c.auth_failed + c.auth_missing + c.replayed + c.reordered, 0u);
  EXPECT_GT(c.telemetry, 0u);
}

TEST(LinkClientAuthenticated, AReplayedAndAReorderedFrameFromTheFirmwareAreRefusedAndCounted) {
  FakeFirmware fw("tcp://127.0.0.1:0", proto::kSchemaHash, true, kKey);
  LinkClient client(keyed(kKey));
  client.open(fw.url());
  Envelope tc;
  tc.mutable_telemetry_config()->set_telemetry_hz(1000);
  ASSERT_EQ(client.command(tc).result(), RESULT_OK);
  client.waitTelemetry([](const Telemetry&) { return true; }, 5.0);
  fw.replay_last = true;
  EXPECT_TRUE(waitFor([&] { return client.counters().replayed >= 1; }, 5.0));
  fw.hold_next = true;
  client.waitTelemetry([](const Telemetry&) { return true; }, 5.0);
  client.waitTelemetry([](const Telemetry&) { return true; }, 5.0);
  fw.release_held = true;
  EXPECT_TRUE(waitFor([&] { return client.counters().reordered >= 1; }, 5.0));
  EXPECT_EQ(client.counters().auth_failed, 0u);
}

TEST(LinkClientAuthenticated, AWrongKeyAndAMissingKeyAreClearErrors) {
  {
    // The fake firmware does not refuse in plain (that is the session's job, tested in
    // firmware_tests): a host with another key hears nothing it can authenticate.
    FakeFirmware fw("tcp://127.0.0.1:0", proto::kSchemaHash, true, kKey);
    LinkClientOptions o = keyed(std::vector<uint8_t>(32, 0x99));
    o.hello_timeout_s = 0.5;
    LinkClient client(o);
    EXPECT_THROW(client.open(fw.url()), Error);
    EXPECT_GE(fw.countersSnapshot().auth_failed, 1u);
  }
  {
    // A keyed host against a plain firmware: the firmware counts the frame it cannot read.
    FakeFirmware fw;
    LinkClientOptions o = keyed(kKey);
    o.hello_timeout_s = 0.5;
    LinkClient client(o);
    EXPECT_THROW(client.open(fw.url()), Error);
    EXPECT_GE(fw.countersSnapshot().auth_unexpected, 1u);
  }
  EXPECT_THAT([] { LinkClient c(keyed(std::vector<uint8_t>(8, 1))); },
              ::testing::ThrowsMessage<Error>(HasSubstr("16 to 64 bytes")));
  // Nothing but a Hello goes out before the session.
  FakeFirmware fw("tcp://127.0.0.1:0", proto::kSchemaHash, true, kKey);
  LinkClient client(keyed(kKey));
  client.connect(fw.url());
  EXPECT_THAT([&] { client.command(jointMove(6)); },
              ::testing::ThrowsMessage<Error>(HasSubstr("Hello comes first")));
}

}  // namespace
}  // namespace apprentice::link

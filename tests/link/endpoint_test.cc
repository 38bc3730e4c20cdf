// LinkEndpoint on the fake byte link: valid envelopes in and out, seq/ack, whole-frame sends,
// and 10,000 random or corrupted frames, each counted under exactly one reason.
#include "firmware/link/endpoint.h"

#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <pb_decode.h>
#include <pb_encode.h>

#include "wire/crc32.h"
#include "hal/fake/fake_hal.h"

namespace apprentice::fw {
using namespace apprentice::wire;
namespace {

using Bytes = std::vector<uint8_t>;

Bytes frameOf(const Bytes& payload) {
  Bytes out(maxFrameSizeFor(payload.size()));
  out.resize(encodeFrame(payload.data(), payload.size(), out.data(), out.size()));
  return out;
}

Bytes encodeEnvelope(const apprentice_link_Envelope& env) {
  Bytes buf(kMaxEnvelopeSize);
  pb_ostream_t os = pb_ostream_from_buffer(buf.data(), buf.size());
  EXPECT_TRUE(pb_encode(&os, apprentice_link_Envelope_fields, &env));
  buf.resize(os.bytes_written);
  return buf;
}

apprentice_link_Envelope heartbeat(uint32_t seq) {
  apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
  env.seq = seq;
  env.which_body = apprentice_link_Envelope_heartbeat_tag;
  return env;
}

uint32_t rxTotal(const apprentice_link_LinkCounters& c) {
  return c.frames_ok + c.bad_crc + c.bad_cobs + c.oversize + c.truncated + c.decode_error +
         c.unknown_body + c.auth_failed + c.auth_missing + c.auth_unexpected + c.replayed + c.reordered;
}

TEST(LinkEndpoint, ReceivesEnvelopesAndTracksPeerSeq) {
  hal::fake::FakeByteLink link;
  LinkEndpoint ep(link);
  apprentice_link_Envelope jm = apprentice_link_Envelope_init_zero;
  jm.seq = 41;
  jm.which_body = apprentice_link_Envelope_joint_move_tag;
  jm.body.joint_move.position_rad_count = 6;
  for (int i = 0; i < 6; ++i) jm.body.joint_move.position_rad[i] = 0.1f * i;
  Bytes wire = frameOf(encodeEnvelope(jm));
  Bytes hb = frameOf(encodeEnvelope(heartbeat(42)));
  wire.insert(wire.end(), hb.begin(), hb.end());
  link.inject(wire.data(), wire.size());

  apprentice_link_Envelope out;
  ASSERT_TRUE(ep.poll(out));
  EXPECT_EQ(out.seq, 41u);
  ASSERT_EQ(out.which_body, apprentice_link_Envelope_joint_move_tag);
  ASSERT_EQ(out.body.joint_move.position_rad_count, 6u);
  EXPECT_FLOAT_EQ(out.body.joint_move.position_rad[5], 0.5f);
  ASSERT_TRUE(ep.poll(out));
  EXPECT_EQ(out.which_body, apprentice_link_Envelope_heartbeat_tag);
  EXPECT_FALSE(ep.poll(out));
  EXPECT_EQ(ep.lastPeerSeq(), 42u);
  EXPECT_EQ(ep.counters().frames_ok, 2u);
}

TEST(LinkEndpoint, SendNumbersFramesAndAcksThePeer) {
  hal::fake::FakeByteLink link;
  LinkEndpoint ep(link);
  Bytes in = frameOf(encodeEnvelope(heartbeat(7)));
  link.inject(in.data(), in.size());
  apprentice_link_Envelope got;
  ASSERT_TRUE(ep.poll(got));

  for (uint32_t k = 1; k <= 3; ++k) {
    apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
    env.which_body = apprentice_link_Envelope_command_ack_tag;
    env.body.command_ack.command_seq = 7;
    std::strcpy(env.body.command_ack.detail, "ok");
    ASSERT_TRUE(ep.send(env));
    EXPECT_EQ(env.seq, k);
    EXPECT_EQ(env.ack, 7u);
  }
  // Decode what the endpoint wrote with a second endpoint reading the other direction.
  Bytes wire(1 << 16);
  wire.resize(link.drain(wire.data(), wire.size()));
  hal::fake::FakeByteLink back;
  back.inject(wire.data(), wire.size());
  LinkEndpoint peer(back);
  for (uint32_t k = 1; k <= 3; ++k) {
    ASSERT_TRUE(peer.poll(got));
    EXPECT_EQ(got.seq, k);
    EXPECT_EQ(got.ack, 7u);
    ASSERT_EQ(got.which_body, apprentice_link_Envelope_command_ack_tag);
    EXPECT_STREQ(got.body.command_ack.detail, "ok");
  }
  EXPECT_FALSE(peer.poll(got));
  EXPECT_EQ(ep.counters().tx_frames, 3u);
}

TEST(LinkEndpoint, SendWritesWholeFrameOrNothing) {
  hal::fake::FakeByteLinkT<64> link;  // room for small frames only
  LinkEndpoint ep(link);
  apprentice_link_Envelope big = apprentice_link_Envelope_init_zero;
  big.which_body = apprentice_link_Envelope_telemetry_tag;
  big.body.telemetry.position_rad_count = 6;
  big.body.telemetry.velocity_rad_s_count = 6;
  big.body.telemetry.torque_nm_count = 6;
  for (int i = 0; i < 6; ++i) big.body.telemetry.position_rad[i] = 1.5f;
  EXPECT_FALSE(ep.send(big));
  EXPECT_EQ(ep.counters().tx_dropped, 1u);
  EXPECT_EQ(link.out_tail - link.out_head, 0u) << "nothing of a dropped frame is written";
  apprentice_link_Envelope hb = heartbeat(0);
  EXPECT_TRUE(ep.send(hb));
  EXPECT_EQ(hb.seq, 2u) << "a dropped frame still uses its seq, so the peer sees the gap";
  // An envelope over its nanopb bound does not encode: counted, not written.
  apprentice_link_Envelope bad = apprentice_link_Envelope_init_zero;
  bad.which_body = apprentice_link_Envelope_joint_move_tag;
  bad.body.joint_move.position_rad_count = 7;
  size_t before = link.out_tail;
  EXPECT_FALSE(ep.send(bad));
  EXPECT_EQ(link.out_tail, before);
  EXPECT_EQ(ep.counters().tx_dropped, 2u);
  EXPECT_EQ(ep.counters().tx_frames, 1u);
}

TEST(LinkEndpoint, UnknownBodyAndDecodeErrorAreCounted) {
  hal::fake::FakeByteLink link;
  LinkEndpoint ep(link);
  // seq = 5, then field 99 (varint 1): a body from a newer schema.
  Bytes unknown = {0x08, 0x05, 0x98, 0x06, 0x01};
  // Wire type 7 does not exist: nanopb fails.
  Bytes malformed = {0xFF, 0xFF, 0xFF};
  // A joint move with a length that runs past the end.
  Bytes short_sub = {0x62, 0x20, 0x0D};
  for (const Bytes& p : {unknown, malformed, short_sub}) {
    Bytes f = frameOf(p);
    link.inject(f.data(), f.size());
  }
  apprentice_link_Envelope out;
  EXPECT_FALSE(ep.poll(out));
  EXPECT_EQ(ep.counters().unknown_body, 1u);
  EXPECT_EQ(ep.counters().decode_error, 2u);
  EXPECT_EQ(ep.counters().frames_ok, 0u);
  EXPECT_EQ(ep.lastPeerSeq(), 5u);
  ep.countUnknownBody();
  ep.countNotHandshaken();
  EXPECT_EQ(ep.counters().unknown_body, 2u);
  EXPECT_EQ(ep.counters().not_handshaken, 1u);
}

TEST(LinkEndpoint, PollWorkIsBoundedPerCall) {
  hal::fake::FakeByteLink link;
  LinkEndpoint ep(link);
  Bytes junk(20000, 0x55);
  link.inject(junk.data(), junk.size());
  apprentice_link_Envelope out;
  EXPECT_FALSE(ep.poll(out));
  EXPECT_EQ(link.in_head, LinkEndpoint::kRxChunk * LinkEndpoint::kMaxReadsPerPoll);
  int calls = 1;
  while (link.in_head != link.in_tail) {
    EXPECT_FALSE(ep.poll(out));
    ++calls;
  }
  EXPECT_EQ(calls, int((junk.size() + 2047) / 2048));
  Bytes tail = {0x00};
  Bytes hb = frameOf(encodeEnvelope(heartbeat(1)));
  tail.insert(tail.end(), hb.begin(), hb.end());
  link.inject(tail.data(), tail.size());
  EXPECT_TRUE(ep.poll(out));
  EXPECT_EQ(ep.counters().oversize, 1u);
}

// The fuzz: 10,000 random or corrupted frames. Each is built so that the test knows
// which counter it must land in (random garbage is classified with the one-shot cobsDecode,
// an implementation independent of the streaming decoder; random payloads with a good CRC
// with nanopb). Nothing may crash, every frame must be counted exactly where expected, and
// a valid frame afterwards must still decode.
TEST(LinkEndpoint, TenThousandRandomOrCorruptedFramesAllCounted) {
  std::mt19937 rng(2026);
  hal::fake::FakeByteLink link;
  LinkEndpoint ep(link);
  apprentice_link_LinkCounters want = apprentice_link_LinkCounters_init_zero;
  uint32_t next_seq = 1;
  std::vector<uint32_t> valid_seqs, got_seqs;
  apprentice_link_Envelope out;

  auto randomNonZero = [&](size_t n) {
    Bytes b(n);
    for (auto& x : b) x = uint8_t(1 + rng() % 255);
    return b;
  };
  auto drainEndpoint = [&] {  // poll() is bounded per call: repeat until the link is empty
    do {
      while (ep.poll(out)) got_seqs.push_back(out.seq);
    } while (link.in_head != link.in_tail);
  };
  // What the endpoint must do with a good-CRC payload p.
  auto expectPayload = [&](const Bytes& p) {
    apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
    pb_istream_t in = pb_istream_from_buffer(p.data(), p.size());
    if (!p.empty() && p[0] == kAuthMarker) ++want.auth_unexpected;  // this endpoint has no key
    else if (!pb_decode(&in, apprentice_link_Envelope_fields, &env)) ++want.decode_error;
    else if (env.which_body == 0) ++want.unknown_body;
    else { ++want.frames_ok; valid_seqs.push_back(env.seq); }
  };

  const int kFrames = 10000;
  for (int i = 0; i < kFrames; ++i) {
    Bytes wire;
    switch (rng() % 8) {
      case 0: {  // a valid envelope
        apprentice_link_Envelope env = heartbeat(next_seq++);
        if (rng() % 2) {
          env.which_body = apprentice_link_Envelope_set_param_tag;
          std::strcpy(env.body.set_param.name, "kp_0");
          env.body.set_param.value = float(rng() % 1000) * 0.01f;
        }
        Bytes p = encodeEnvelope(env);
        expectPayload(p);
        wire = frameOf(p);
        break;
      }
      case 1: {  // a bit flipped in payload or CRC before COBS: always a bad CRC
        Bytes p = encodeEnvelope(heartbeat(1000000 + i));
        uint32_t crc = crc32(p.data(), p.size());
        for (int k = 0; k < 4; ++k) p.push_back(uint8_t(crc >> (8 * k)));
        size_t bit = rng() % (p.size() * 8);
        p[bit / 8] ^= uint8_t(1u << (bit % 8));
        wire.resize(cobsMaxEncodedSize(p.size()) + 1);
        wire.resize(cobsEncode(p.data(), p.size(), wire.data(), wire.size()));
        wire.push_back(0);
        ++want.bad_crc;
        break;
      }
      case 2: {  // delimiter inside a COBS block
        size_t len = 1 + rng() % 100;
        wire.push_back(uint8_t(len + 2 + rng() % (253 - len)));
        Bytes body = randomNonZero(len);
        wire.insert(wire.end(), body.begin(), body.end());
        wire.push_back(0);
        ++want.bad_cobs;
        break;
      }
      case 3: {  // oversize: longer than the largest (authenticated) frame the decoder holds
        wire = randomNonZero(kMaxAuthFrameSize + rng() % 2000);
        wire.push_back(0);
        ++want.oversize;
        break;
      }
      case 4: {  // truncated: 0 to 3 bytes
        Bytes p = randomNonZero(rng() % 4);
        wire.push_back(uint8_t(p.size() + 1));
        wire.insert(wire.end(), p.begin(), p.end());
        wire.push_back(0);
        ++want.truncated;
        break;
      }
      case 5: {  // random payload with a good CRC: valid, malformed or bodiless
        Bytes p(rng() % (kMaxEnvelopeSize + 1));
        for (auto& x : p) x = uint8_t(rng());
        expectPayload(p);
        wire = frameOf(p);
        break;
      }
      case 6: {  // a body tag this firmware does not know
        uint32_t field = 1000 + rng() % 1000;  // far above every body tag in link.proto
        Bytes p = {0x08, 0x01};  // seq = 1
        uint32_t key = field << 3;
        while (key >= 0x80) { p.push_back(uint8_t(key | 0x80)); key >>= 7; }
        p.push_back(uint8_t(key));
        p.push_back(uint8_t(rng() % 0x80));
        wire = frameOf(p);
        ++want.unknown_body;
        break;
      }
      default: {  // random non-zero garbage ended by a delimiter (short enough not to be oversize)
        wire = randomNonZero(1 + rng() % 300);
        Bytes dec(wire.size());
        size_t n = cobsDecode(wire.data(), wire.size(), dec.data(), dec.size());
        if (n == 0 && !(wire.size() == 1 && wire[0] == 0x01)) {
          ++want.bad_cobs;
        } else if (n < 4) {
          ++want.truncated;
        } else {
          dec.resize(n);
          uint32_t crc = crc32(dec.data(), n - 4);
          uint32_t got = uint32_t(dec[n - 4]) | uint32_t(dec[n - 3]) << 8 |
                         uint32_t(dec[n - 2]) << 16 | uint32_t(dec[n - 1]) << 24;
          if (crc != got) ++want.bad_crc;
          else expectPayload(Bytes(dec.begin(), dec.end() - 4));
        }
        wire.push_back(0);
        break;
      }
    }
    link.inject(wire.data(), wire.size());
    if (link.in_tail - link.in_head > 32 * 1024) drainEndpoint();
  }
  drainEndpoint();
  const auto& c = ep.counters();
  EXPECT_EQ(rxTotal(c), uint32_t(kFrames)) << "every frame counted exactly once";
  EXPECT_EQ(c.frames_ok, want.frames_ok);
  EXPECT_EQ(c.bad_crc, want.bad_crc);
  EXPECT_EQ(c.bad_cobs, want.bad_cobs);
  EXPECT_EQ(c.oversize, want.oversize);
  EXPECT_EQ(c.truncated, want.truncated);
  EXPECT_EQ(c.decode_error, want.decode_error);
  EXPECT_EQ(c.unknown_body, want.unknown_body);
  EXPECT_GT(want.bad_cobs, 500u);
  EXPECT_GT(want.frames_ok, 1000u);
  EXPECT_EQ(got_seqs, valid_seqs) << "every valid frame came through, in order";
  // And the link still works.
  Bytes last = frameOf(encodeEnvelope(heartbeat(999999)));
  link.inject(last.data(), last.size());
  ASSERT_TRUE(ep.poll(out));
  EXPECT_EQ(out.seq, 999999u);
}

}  // namespace
}  // namespace apprentice::fw

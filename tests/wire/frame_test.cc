// Framing: round trips (many zeros, the maximum size), the bounds against the generated
// nanopb sizes, and the streaming decoder on garbage, truncated, oversize and bad-CRC input
// with the exact counters.
#include "wire/frame.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <pb_encode.h>

#include "tests/wire/bytes.h"
#include "wire/crc32.h"

namespace apprentice::wire {
namespace {

using testing::Bytes;

Bytes frameOf(const Bytes& payload) {
  return testing::written(maxFrameSizeFor(payload.size()), [&](uint8_t* out, size_t cap) {
    return encodeFrame(payload.data(), payload.size(), out, cap);
  });
}

template <typename D>
std::vector<Bytes> feed(D& dec, const Bytes& wire, std::vector<FrameEvent>* events = nullptr) {
  std::vector<Bytes> got;
  for (uint8_t b : wire) {
    FrameEvent ev = dec.push(b);
    if (ev != FrameEvent::kNone && events) events->push_back(ev);
    if (ev == FrameEvent::kFrame) got.emplace_back(dec.payload(), dec.payload() + dec.size());
  }
  return got;
}

TEST(LinkFrame, BoundsFollowGeneratedSizes) {
  EXPECT_EQ(kMaxEnvelopeSize, size_t(apprentice_link_Envelope_size));
  // COBS of Envelope + CRC: one code byte per started 254-byte run, plus the delimiter.
  const size_t p = apprentice_link_Envelope_size + 4;
  EXPECT_EQ(kMaxFrameSize, p + (p + 253) / 254 + 1);
  // The largest envelope nanopb can produce really fits: a full ModelChunk.
  apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
  env.seq = 0xFFFFFFFFu;
  env.ack = 0xFFFFFFFFu;
  env.which_body = apprentice_link_Envelope_model_chunk_tag;
  auto& c = env.body.model_chunk;
  c.kind = c.total_size = c.offset = 0xFFFFFFFFu;
  c.total_crc32 = 0xFFFFFFFFu;
  c.data.size = sizeof(c.data.bytes);
  for (size_t i = 0; i < c.data.size; ++i) c.data.bytes[i] = uint8_t(0x80 | i);
  uint8_t buf[kMaxEnvelopeSize];
  pb_ostream_t os = pb_ostream_from_buffer(buf, sizeof(buf));
  ASSERT_TRUE(pb_encode(&os, apprentice_link_Envelope_fields, &env));
  EXPECT_LE(os.bytes_written, kMaxEnvelopeSize);
  EXPECT_GT(os.bytes_written, kMaxEnvelopeSize - 16) << "the bound should be nearly reached";
  uint8_t frame[kMaxFrameSize];
  EXPECT_GT(encodeFrame(buf, os.bytes_written, frame, sizeof(frame)), 0u);
}

TEST(LinkFrame, RoundTripsIncludingZerosAndMaxSize) {
  std::mt19937 rng(3);
  std::vector<Bytes> payloads = {
      Bytes{},                              // empty envelope: just the CRC
      Bytes(kMaxEnvelopeSize, 0x00),        // all zeros, max size
      Bytes(kMaxEnvelopeSize, 0xFF),        // no zeros, max size (two full COBS blocks)
      Bytes(254, 0x11), Bytes(253, 0x22), Bytes(255, 0x33), Bytes(1, 0),
  };
  for (int i = 0; i < 200; ++i) {
    Bytes p(rng() % (kMaxEnvelopeSize + 1));
    for (auto& b : p) b = (rng() % 3 == 0) ? 0 : uint8_t(rng());
    payloads.push_back(p);
  }
  Bytes wire;
  for (const auto& p : payloads) {
    Bytes f = frameOf(p);
    EXPECT_LE(f.size(), kMaxFrameSize);
    EXPECT_EQ(f.back(), 0x00);
    for (size_t k = 0; k + 1 < f.size(); ++k) ASSERT_NE(f[k], 0x00);
    wire.insert(wire.end(), f.begin(), f.end());
  }
  FrameDecoder dec;
  auto got = feed(dec, wire);
  ASSERT_EQ(got.size(), payloads.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], payloads[i]) << "payload " << i;
  EXPECT_EQ(dec.counters().frames_ok, payloads.size());
  EXPECT_EQ(dec.counters().bad_crc + dec.counters().bad_cobs + dec.counters().oversize +
                dec.counters().truncated,
            0u);
}

TEST(LinkFrame, CrcIsLittleEndianInsideCobs) {
  Bytes p = {0x01, 0x02, 0x03};
  Bytes f = frameOf(p);
  uint8_t raw[16];
  size_t n = cobsDecode(f.data(), f.size() - 1, raw, sizeof(raw));
  ASSERT_EQ(n, 7u);
  uint32_t crc = crc32(p.data(), p.size());
  EXPECT_EQ(raw[3], uint8_t(crc));
  EXPECT_EQ(raw[6], uint8_t(crc >> 24));
}

TEST(LinkFrame, EncodeRefusesSmallBuffer) {
  Bytes p(100, 0x5A);
  Bytes out(maxFrameSizeFor(p.size()));
  size_t need = encodeFrame(p.data(), p.size(), out.data(), out.size());
  ASSERT_GT(need, 0u);
  EXPECT_EQ(encodeFrame(p.data(), p.size(), out.data(), need - 1), 0u);
}

TEST(LinkFrame, DecoderCountsEachKindOfBadFrameExactly) {
  FrameDecoder dec;
  std::vector<FrameEvent> ev;
  Bytes good = frameOf({0x10, 0x00, 0x20});

  // Truncated: COBS-valid frames with fewer than 4 decoded bytes.
  feed(dec, {0x01, 0x00}, &ev);                    // empty payload
  feed(dec, {0x03, 0x11, 0x22, 0x00}, &ev);        // 2 bytes
  feed(dec, {0x04, 0x11, 0x22, 0x33, 0x00}, &ev);  // 3 bytes
  // Bad COBS: the delimiter arrives inside a block.
  feed(dec, {0x05, 0x11, 0x00}, &ev);
  // Bad CRC: a good frame with one data byte flipped (keeping it non-zero).
  Bytes bad = good;
  bad[1] ^= 0x40;
  feed(dec, bad, &ev);
  // Oversize: more decoded bytes than an Envelope + CRC; dropped up to its 0x00.
  Bytes big = frameOf(Bytes(kMaxEnvelopeSize + 1, 0x77));
  feed(dec, big, &ev);
  Bytes huge(5000, 0x42);
  huge.push_back(0x00);
  feed(dec, huge, &ev);
  // Empty frames (repeated delimiters) are not errors.
  feed(dec, {0x00, 0x00, 0x00}, &ev);
  // And a good frame afterwards still decodes.
  auto got = feed(dec, good, &ev);

  const auto& c = dec.counters();
  EXPECT_EQ(c.truncated, 3u);
  EXPECT_EQ(c.bad_cobs, 1u);
  EXPECT_EQ(c.bad_crc, 1u);
  EXPECT_EQ(c.oversize, 2u);
  EXPECT_EQ(c.frames_ok, 1u);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], (Bytes{0x10, 0x00, 0x20}));
  std::vector<FrameEvent> want = {FrameEvent::kTruncated, FrameEvent::kTruncated,
                                  FrameEvent::kTruncated, FrameEvent::kBadCobs,
                                  FrameEvent::kBadCrc,    FrameEvent::kOversize,
                                  FrameEvent::kOversize,  FrameEvent::kFrame};
  EXPECT_EQ(ev, want);
}

TEST(LinkFrame, ExactlyMaxPayloadIsAcceptedOneMoreIsNot) {
  FrameDecoder dec;
  auto got = feed(dec, frameOf(Bytes(kMaxEnvelopeSize, 0x00)));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].size(), kMaxEnvelopeSize);
  got = feed(dec, frameOf(Bytes(kMaxEnvelopeSize + 1, 0x00)));
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(dec.counters().oversize, 1u);
}

TEST(LinkFrame, GarbageNeverYieldsAFrameAndResyncs) {
  std::mt19937 rng(11);
  FrameDecoder dec;
  Bytes garbage(200000);
  for (auto& b : garbage) b = uint8_t(rng());
  auto got = feed(dec, garbage);
  // A random frame passes the CRC with probability 2^-32: none expected here.
  EXPECT_TRUE(got.empty());
  const auto& c = dec.counters();
  EXPECT_GT(c.bad_cobs + c.bad_crc + c.truncated + c.oversize, 100u);
  // After garbage, a delimiter then a good frame decodes.
  Bytes tail = {0x00};
  Bytes good = frameOf({1, 2, 3, 4, 5});
  tail.insert(tail.end(), good.begin(), good.end());
  got = feed(dec, tail);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], (Bytes{1, 2, 3, 4, 5}));
}

TEST(LinkFrame, LargerDecoderForHostMessages) {
  FrameDecoderN<4096> dec;
  Bytes p(4096);
  for (size_t i = 0; i < p.size(); ++i) p[i] = uint8_t(i % 7);
  auto got = feed(dec, frameOf(p));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], p);
  EXPECT_EQ(dec.maxPayload(), 4096u);
}

}  // namespace
}  // namespace apprentice::wire

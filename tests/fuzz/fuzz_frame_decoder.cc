// Fuzz target: the link's streaming frame decoder (COBS, CRC-32, length) on any byte stream.
// Every frame it hands out is at most an Envelope long, encodes back to a frame that decodes
// to the same payload, and every completed non-empty frame lands in exactly one counter.
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "tests/fuzz/fuzz_check.h"
#include "wire/frame.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apprentice::wire;
  FrameDecoder decoder;
  uint32_t events = 0;
  for (size_t i = 0; i < size; ++i) {
    const FrameEvent e = decoder.push(data[i]);
    if (e == FrameEvent::kNone) continue;
    ++events;
    if (e != FrameEvent::kFrame) continue;
    FUZZ_CHECK(decoder.size() <= kMaxEnvelopeSize);
    uint8_t payload[kMaxEnvelopeSize];
    const size_t n = decoder.size();
    memcpy(payload, decoder.payload(), n);
    uint8_t frame[kMaxFrameSize];
    const size_t len = encodeFrame(payload, n, frame, sizeof(frame));
    FUZZ_CHECK(len > 0 && len <= kMaxFrameSize);
    FrameDecoder again;
    FrameEvent last = FrameEvent::kNone;
    for (size_t k = 0; k < len; ++k) last = again.push(frame[k]);
    FUZZ_CHECK(last == FrameEvent::kFrame);
    FUZZ_CHECK(again.size() == n && memcmp(again.payload(), payload, n) == 0);
  }
  const FrameCounters& c = decoder.counters();
  FUZZ_CHECK(c.frames_ok + c.bad_cobs + c.bad_crc + c.oversize + c.truncated == events);
  return 0;
}

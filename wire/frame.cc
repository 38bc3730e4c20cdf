#include "wire/frame.h"

#include "wire/crc32.h"

namespace apprentice::wire {

size_t encodeFrame(const uint8_t* payload, size_t n, uint8_t* out, size_t cap) {
  // COBS over payload followed by its CRC, so the payload is never copied into a scratch
  // buffer; the last byte of out is kept for the delimiter.
  const uint32_t crc = crc32(payload, n);
  const uint8_t tail[kCrcSize] = {uint8_t(crc), uint8_t(crc >> 8), uint8_t(crc >> 16),
                                  uint8_t(crc >> 24)};
  if (cap < 2) return 0;
  CobsEncoder e(out, cap - 1);
  const size_t total = n + kCrcSize;
  for (size_t i = 0; i < total; ++i)
    if (!e.push(i < n ? payload[i] : tail[i - n], i + 1 < total)) return 0;
  size_t o = e.finish();
  if (o == 0) return 0;
  out[o++] = 0x00;
  return o;
}

void FrameDecoderBase::reset() {
  len_ = 0;
  remaining_ = 0;
  pending_zero_ = false;
  started_ = false;
  dropping_ = false;
}

FrameEvent FrameDecoderBase::push(uint8_t byte) {
  if (byte == 0x00) return finish();
  started_ = true;
  if (dropping_) return FrameEvent::kNone;
  if (remaining_ == 0) {  // a code byte
    if (pending_zero_) {
      if (len_ >= cap_) {
        dropping_ = true;
        return FrameEvent::kNone;
      }
      buf_[len_++] = 0x00;
    }
    remaining_ = static_cast<uint8_t>(byte - 1u);
    pending_zero_ = byte != 0xFF;
    return FrameEvent::kNone;
  }
  if (len_ >= cap_) {
    dropping_ = true;
    return FrameEvent::kNone;
  }
  buf_[len_++] = byte;
  --remaining_;
  return FrameEvent::kNone;
}

FrameEvent FrameDecoderBase::finish() {
  FrameEvent ev;
  if (!started_) {
    ev = FrameEvent::kNone;
  } else if (dropping_) {
    ++counters_.oversize;
    ev = FrameEvent::kOversize;
  } else if (remaining_ != 0) {
    ++counters_.bad_cobs;
    ev = FrameEvent::kBadCobs;
  } else if (len_ < kCrcSize) {
    ++counters_.truncated;
    ev = FrameEvent::kTruncated;
  } else {
    const size_t n = len_ - kCrcSize;
    const uint32_t want = uint32_t(buf_[n]) | uint32_t(buf_[n + 1]) << 8 |
                          uint32_t(buf_[n + 2]) << 16 | uint32_t(buf_[n + 3]) << 24;
    if (crc32(buf_, n) != want) {
      ++counters_.bad_crc;
      ev = FrameEvent::kBadCrc;
    } else {
      ++counters_.frames_ok;
      size_ = n;
      ev = FrameEvent::kFrame;
    }
  }
  reset();
  return ev;
}

}  // namespace apprentice::wire

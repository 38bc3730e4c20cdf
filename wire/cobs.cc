#include "wire/cobs.h"

namespace apprentice::wire {

bool CobsEncoder::push(uint8_t byte, bool more) {
  if (byte != 0) {
    if (!room()) return false;
    out_[o_++] = byte;
    ++code_;
    // A full block (254 data bytes) ends without an implied zero; start a new block only if
    // input remains, so input ending in a full block gets no trailing 0x01.
    if (code_ < 0xFF || !more) return true;
  }
  if (!room()) return false;
  out_[code_idx_] = code_;
  code_idx_ = o_++;
  code_ = 1;
  return true;
}

size_t CobsEncoder::finish() {
  if (full_ || cap_ == 0) return 0;
  out_[code_idx_] = code_;
  return o_;
}

bool CobsEncoder::room() {
  if (o_ >= cap_) full_ = true;
  return !full_;
}

size_t cobsEncode(const uint8_t* in, size_t n, uint8_t* out, size_t cap) {
  CobsEncoder e(out, cap);
  for (size_t i = 0; i < n; ++i)
    if (!e.push(in[i], i + 1 < n)) return 0;
  return e.finish();
}

size_t cobsDecode(const uint8_t* in, size_t n, uint8_t* out, size_t cap) {
  if (n == 0) return 0;
  size_t i = 0, o = 0;
  while (i < n) {
    const uint8_t code = in[i++];
    if (code == 0) return 0;
    const size_t len = code - 1u;
    if (len > n - i) return 0;  // block runs past the end
    if (len > cap - o) return 0;
    for (size_t k = 0; k < len; ++k) {
      if (in[i] == 0) return 0;
      out[o++] = in[i++];
    }
    // Every block but a full one (0xFF) and the last one stands for a zero after its data.
    if (code != 0xFF && i < n) {
      if (o >= cap) return 0;
      out[o++] = 0;
    }
  }
  return o;
}

}  // namespace apprentice::wire

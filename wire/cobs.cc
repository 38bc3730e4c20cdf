#include "wire/cobs.h"

namespace apprentice::wire {

size_t cobsEncode(const uint8_t* in, size_t n, uint8_t* out, size_t cap) {
  if (cap == 0) return 0;
  size_t code_idx = 0;  // where the current block's code byte goes
  size_t o = 1;         // next output byte
  uint8_t code = 1;     // 1 + data bytes in the current block
  for (size_t i = 0; i < n; ++i) {
    if (in[i] == 0) {
      out[code_idx] = code;
      if (o >= cap) return 0;
      code_idx = o++;
      code = 1;
    } else {
      if (o >= cap) return 0;
      out[o++] = in[i];
      ++code;
      // A full block (254 data bytes) ends without an implied zero; start a new block only
      // if input remains, so input ending in a full block gets no trailing 0x01.
      if (code == 0xFF && i + 1 < n) {
        out[code_idx] = code;
        if (o >= cap) return 0;
        code_idx = o++;
        code = 1;
      }
    }
  }
  out[code_idx] = code;
  return o;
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

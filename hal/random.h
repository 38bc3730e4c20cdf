// A source of unpredictable bytes: a hardware TRNG on a board, the kernel's getrandom() in
// simulation. The firmware draws its link nonces from it (docs/link.md "Authenticated link").
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace apprentice::hal {

class Random {
 public:
  virtual ~Random() = default;
  /// Fills buf[0, n) with random bytes; false if the source failed (the caller refuses
  /// what needed them).
  virtual bool fill(uint8_t* buf, size_t n) = 0;
};

}  // namespace apprentice::hal

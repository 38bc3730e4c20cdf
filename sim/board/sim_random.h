// The simulated board's random source: the kernel's getrandom(), as a TRNG would be on a board.
#pragma once
#include <sys/random.h>

#include "hal/random.h"

namespace apprentice::sim {

class SimRandom final : public hal::Random {
 public:
  bool fill(uint8_t* buf, size_t n) override {
    size_t done = 0;
    while (done < n) {
      const ssize_t got = getrandom(buf + done, n - done, 0);
      if (got <= 0) return false;
      done += size_t(got);
    }
    return true;
  }
};

}  // namespace apprentice::sim

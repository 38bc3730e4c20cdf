// Firmware time: the only clock the firmware reads (DESIGN.md "Time").
#pragma once
#include <stdint.h>

namespace apprentice::hal {

/// Monotonic firmware time. In simulation it is simulated time, advanced in lockstep with the
/// control tick; on a board it is a hardware timer.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Microseconds since power-up.
  virtual uint64_t micros() const = 0;
};

}  // namespace apprentice::hal

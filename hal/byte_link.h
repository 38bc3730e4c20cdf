// A byte stream to the host: a UART on a board, a TCP socket or pseudo-terminal in simulation.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace apprentice::hal {

class ByteLink {
 public:
  virtual ~ByteLink() = default;
  /// Copies up to max bytes that have arrived into buf without blocking; returns the count.
  virtual size_t read(uint8_t* buf, size_t max) = 0;
  /// Bytes that can be written now without blocking or loss.
  virtual size_t writable() const = 0;
  /// Queues up to n bytes without blocking; returns how many were taken.
  virtual size_t write(const uint8_t* buf, size_t n) = 0;
  /// True while a peer is attached (always true for a UART).
  virtual bool connected() const { return true; }
};

}  // namespace apprentice::hal

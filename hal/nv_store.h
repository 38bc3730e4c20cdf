// Non-volatile memory (flash on a board, a file in simulation) for parameters and models.
#pragma once
#include <stddef.h>
#include <stdint.h>
#include "hal/status.h"

namespace apprentice::hal {

class NvStore {
 public:
  virtual ~NvStore() = default;
  /// Total bytes.
  virtual size_t size() const = 0;
  /// Erase unit: writes are done in whole sectors after an erase.
  virtual size_t sectorSize() const = 0;
  virtual Status read(size_t offset, uint8_t* buf, size_t n) = 0;
  /// Erases the sector containing offset (all bytes become 0xFF).
  virtual Status eraseSector(size_t offset) = 0;
  /// Programs bytes in an erased region. A power cut may leave any prefix written.
  virtual Status write(size_t offset, const uint8_t* buf, size_t n) = 0;
};

}  // namespace apprentice::hal

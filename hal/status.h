// Status codes every HAL call returns: no exceptions, no allocation (DESIGN.md, AP_HAL style).
#pragma once
#include <stdint.h>

namespace apprentice::hal {

enum class Status : uint8_t {
  kOk = 0,
  kNotSupported,  ///< the device or backend does not offer this optional operation
  kNoData,        ///< nothing new to read yet (for example no glove sample this tick)
  kInvalid,       ///< an argument was out of range
  kError,         ///< the device failed
};

}  // namespace apprentice::hal

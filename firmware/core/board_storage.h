// Static storage for the one Firmware instance of a board, so its RAM shows in .bss as it
// would on a microcontroller. A board's main constructs it with placement new.
#pragma once
#include <new>

#include "firmware/core/firmware.h"

namespace apprentice::fw {

/// Constructs the board's Firmware in static storage (once) and returns it.
Firmware& constructBoardFirmware(const hal::Hal& hal, const FirmwareConfig& config);

}  // namespace apprentice::fw

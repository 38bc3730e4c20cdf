#include "firmware/core/board_storage.h"

namespace apprentice::fw {

namespace {
alignas(Firmware) unsigned char g_firmware_storage[sizeof(Firmware)];
}

Firmware& constructBoardFirmware(const hal::Hal& hal, const FirmwareConfig& config) {
  return *new (g_firmware_storage) Firmware(hal, config);
}

}  // namespace apprentice::fw

// The firmware image for the MPS2-AN500 board: the firmware in static storage on the board's
// HAL, ticked at 1 kHz by SysTick. The host talks to it on UART0, e.g.
//   qemu-system-arm -M mps2-an500 -nographic -monitor none -serial tcp:127.0.0.1:5555,server=on
//     -kernel apprentice-m7.elf
#include <string.h>

#include "firmware/boards/mps2_an500/board.h"
#include "firmware/core/board_storage.h"
#include "firmware/core/firmware.h"

namespace {

using apprentice::fw::StoreLayout;

// The store lives outside the MCU (a QSPI flash on a real board), 4 KiB sectors.
__attribute__((section(".extmem"))) uint8_t g_store_memory[StoreLayout::kMinimumSize];

}  // namespace

int main() {
  using namespace apprentice;
  mps2::startSysTick();
  memset(g_store_memory, 0xFF, sizeof(g_store_memory));  // a new chip comes erased
  static mps2::SysTickClock clock;
  static mps2::UartByteLink link(115200);
  static mps2::MemoryNvStore store(g_store_memory, sizeof(g_store_memory), 4096);
  const hal::Hal hal{clock, link, store, {}, "mps2-an500"};
  fw::Firmware& firmware = fw::constructBoardFirmware(hal, fw::defaultFirmwareConfig());
  firmware.init();
  uint32_t last_ms = mps2::millis();
  for (;;) {
    while (mps2::millis() == last_ms) __asm volatile("wfi");
    ++last_ms;
    firmware.tick();
  }
}

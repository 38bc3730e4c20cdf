// The MPS2-AN500 board (QEMU's mps2-an500: a Cortex-M7 at 25 MHz) as a hal::Hal: the clock
// from SysTick, the link to the host on UART0 (a CMSDK APB UART, QEMU's first serial port)
// and the non-volatile store in the board's external memory. It has no arm, gripper or glove:
// the firmware answers their commands "not supported".
#pragma once
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "hal/hal.h"

namespace apprentice::mps2 {

constexpr uint32_t kCpuHz = 25000000;             ///< SYSCLK of the MPS2 FPGA images
constexpr uint32_t kSysTicksPerMs = kCpuHz / 1000;

/// Starts SysTick at 1 kHz on the processor clock, its interrupt counting milliseconds.
void startSysTick();
/// Processor clock cycles (25 MHz) since startSysTick(), from the millisecond count and
/// SysTick's current value. Under qemu-system-arm -icount shift=0 one instruction advances
/// the virtual clock 1 ns, so one count is 40 instructions.
uint64_t sysTicks();
/// Starts the first timer of the board's CMSDK dual timer free-running at the processor clock.
void startCycleCounter();
/// Processor clock cycles since startCycleCounter(), modulo 2^32 (171 s at 25 MHz): one
/// register read, so the difference of two readings is exact across wraps. Under
/// qemu-system-arm -icount shift=0 one count is 40 instructions.
uint32_t cycles();
/// Milliseconds since startSysTick() (the SysTick interrupt's count).
uint32_t millis();
/// What every unhandled exception ends in; the test image replaces it (it is weak) to report
/// the fault and stop the emulator. By default it stops the core in a loop.
void onFault();

class SysTickClock final : public hal::Clock {
 public:
  uint64_t micros() const override { return sysTicks() / (kSysTicksPerMs / 1000); }
};

/// UART0 of the board, polled. What the firmware writes goes into a ring of two frames that
/// every read() and write() drains into the transmit register as it frees (a real board's
/// DMA would do that); read() takes what the receive register holds.
class UartByteLink final : public hal::ByteLink {
 public:
  static constexpr size_t kTxRing = 2048;
  /// Enables the receiver and transmitter at baud (bits per second).
  explicit UartByteLink(uint32_t baud);
  size_t read(uint8_t* buf, size_t max) override;
  size_t writable() const override { return kTxRing - (tx_tail_ - tx_head_); }
  size_t write(const uint8_t* buf, size_t n) override;

 private:
  void pump();
  uint8_t tx_[kTxRing];
  size_t tx_head_ = 0, tx_tail_ = 0;
};

/// Flash semantics over memory: a sector erases to 0xFF, programming only clears bits.
class MemoryNvStore final : public hal::NvStore {
 public:
  MemoryNvStore(uint8_t* mem, size_t bytes, size_t sector) : mem_(mem), bytes_(bytes), sector_(sector) {}
  size_t size() const override { return bytes_; }
  size_t sectorSize() const override { return sector_; }
  hal::Status read(size_t offset, uint8_t* buf, size_t n) override;
  hal::Status eraseSector(size_t offset) override;
  hal::Status write(size_t offset, const uint8_t* buf, size_t n) override;

 private:
  uint8_t* mem_;
  size_t bytes_, sector_;
};

}  // namespace apprentice::mps2

#include "firmware/boards/mps2_an500/board.h"

namespace apprentice::mps2 {

namespace {

volatile uint32_t& reg(uintptr_t address) { return *reinterpret_cast<volatile uint32_t*>(address); }

// SysTick (ARMv7-M system control space).
constexpr uintptr_t kSystCsr = 0xE000E010, kSystRvr = 0xE000E014, kSystCvr = 0xE000E018;
constexpr uint32_t kCsrEnable = 1u << 0, kCsrTickInt = 1u << 1, kCsrProcessorClock = 1u << 2;
constexpr uintptr_t kIcsr = 0xE000ED04;  // interrupt control and state
constexpr uint32_t kIcsrSysTickPending = 1u << 26;

// UART0: a CMSDK APB UART.
constexpr uintptr_t kUart0 = 0x40004000;
constexpr uintptr_t kUartData = kUart0 + 0x00, kUartState = kUart0 + 0x04, kUartCtrl = kUart0 + 0x08,
                    kUartBaudDiv = kUart0 + 0x10;
constexpr uint32_t kStateTxFull = 1u << 0, kStateRxFull = 1u << 1;
constexpr uint32_t kCtrlTxEnable = 1u << 0, kCtrlRxEnable = 1u << 1;

// The first timer of the CMSDK APB dual timer.
constexpr uintptr_t kTimer1Load = 0x40002000, kTimer1Value = 0x40002004, kTimer1Control = 0x40002008;
constexpr uint32_t kTimerEnable = 1u << 7, kTimer32Bit = 1u << 1;  // free-running, no prescale

volatile uint32_t g_millis = 0;

}  // namespace

}  // namespace apprentice::mps2

extern "C" void SysTick_Handler() { apprentice::mps2::g_millis = apprentice::mps2::g_millis + 1; }

namespace apprentice::mps2 {

void startSysTick() {
  reg(kSystCsr) = 0;
  reg(kSystRvr) = kSysTicksPerMs - 1;
  reg(kSystCvr) = 0;
  g_millis = 0;
  reg(kSystCsr) = kCsrEnable | kCsrTickInt | kCsrProcessorClock;
}

uint64_t sysTicks() {
  // SysTick counts down from kSysTicksPerMs - 1 and reloads at zero. Read it between two
  // equal millisecond counts; if it has reloaded but its interrupt is still pending (not yet
  // taken), the millisecond it completed is not counted yet: add it.
  uint32_t ms, value, pending;
  do {
    ms = g_millis;
    value = reg(kSystCvr);
    pending = reg(kIcsr) & kIcsrSysTickPending;
  } while (ms != g_millis);
  if (pending && value >= kSysTicksPerMs / 2) ++ms;
  return static_cast<uint64_t>(ms) * kSysTicksPerMs + (kSysTicksPerMs - 1 - value);
}

uint32_t millis() { return g_millis; }

void startCycleCounter() {
  reg(kTimer1Control) = 0;
  reg(kTimer1Load) = 0xFFFFFFFFu;
  reg(kTimer1Control) = kTimerEnable | kTimer32Bit;
}

uint32_t cycles() { return 0xFFFFFFFFu - reg(kTimer1Value); }

__attribute__((weak)) void onFault() {
  for (;;) __asm volatile("wfi");
}

UartByteLink::UartByteLink(uint32_t baud) {
  reg(kUartBaudDiv) = kCpuHz / baud;
  reg(kUartCtrl) = kCtrlTxEnable | kCtrlRxEnable;
}

void UartByteLink::pump() {
  while (tx_head_ != tx_tail_ && !(reg(kUartState) & kStateTxFull)) reg(kUartData) = tx_[tx_head_++ % kTxRing];
}

size_t UartByteLink::read(uint8_t* buf, size_t max) {
  pump();
  size_t n = 0;
  while (n < max && (reg(kUartState) & kStateRxFull)) buf[n++] = static_cast<uint8_t>(reg(kUartData));
  return n;
}

size_t UartByteLink::write(const uint8_t* buf, size_t n) {
  size_t k = 0;
  while (k < n && writable() > 0) tx_[tx_tail_++ % kTxRing] = buf[k++];
  pump();
  return k;
}

hal::Status MemoryNvStore::read(size_t offset, uint8_t* buf, size_t n) {
  if (offset > bytes_ || n > bytes_ - offset) return hal::Status::kInvalid;
  memcpy(buf, mem_ + offset, n);
  return hal::Status::kOk;
}

hal::Status MemoryNvStore::eraseSector(size_t offset) {
  if (offset >= bytes_) return hal::Status::kInvalid;
  memset(mem_ + offset / sector_ * sector_, 0xFF, sector_);
  return hal::Status::kOk;
}

hal::Status MemoryNvStore::write(size_t offset, const uint8_t* buf, size_t n) {
  if (offset > bytes_ || n > bytes_ - offset) return hal::Status::kInvalid;
  for (size_t i = 0; i < n; ++i) mem_[offset + i] &= buf[i];
  return hal::Status::kOk;
}

}  // namespace apprentice::mps2

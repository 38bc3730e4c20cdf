// Reset and exception vectors of the Cortex-M7 image: the reset handler turns on the FPU,
// copies .data from flash, zeroes .bss and the external-memory section, runs the static
// constructors and calls main(). Nothing here allocates; static destructors never run (the
// firmware never returns from main).
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "firmware/boards/mps2_an500/board.h"

extern "C" {
extern uint32_t __data_start[], __data_end[], __data_load[];
extern uint32_t __bss_start[], __bss_end[], __extmem_start[], __extmem_end[];
extern uint32_t __stack_top[];
extern void (*__preinit_array_start[])(), (*__preinit_array_end[])();
extern void (*__init_array_start[])(), (*__init_array_end[])();
int main();

void Reset_Handler();
void Default_Handler();
void SysTick_Handler();

// Static objects register their destructors here; they would only run at exit, which a
// firmware never reaches, so nothing is recorded (and no allocator is pulled in).
void* __dso_handle = nullptr;
int __aeabi_atexit(void*, void (*)(void*), void*) { return 0; }
// A pure virtual call is a bug: stop like any other fault.
void __cxa_pure_virtual() { Default_Handler(); }
}

// Deleting destructors of classes with a virtual destructor name operator delete; no object
// of the image is ever deleted, so it is never called and no heap is linked.
void operator delete(void*) noexcept { Default_Handler(); }
void operator delete(void*, size_t) noexcept { Default_Handler(); }

namespace {
volatile uint32_t& reg(uintptr_t address) { return *reinterpret_cast<volatile uint32_t*>(address); }
}  // namespace

extern "C" void Reset_Handler() {
  // Full access to CP10 and CP11 (the FPU) before any floating-point instruction.
  reg(0xE000ED88) |= 0xFu << 20;
  __asm volatile("dsb\n isb" ::: "memory");
  memcpy(__data_start, __data_load,
         static_cast<size_t>(reinterpret_cast<char*>(__data_end) - reinterpret_cast<char*>(__data_start)));
  memset(__bss_start, 0,
         static_cast<size_t>(reinterpret_cast<char*>(__bss_end) - reinterpret_cast<char*>(__bss_start)));
  memset(__extmem_start, 0,
         static_cast<size_t>(reinterpret_cast<char*>(__extmem_end) - reinterpret_cast<char*>(__extmem_start)));
  for (auto* f = __preinit_array_start; f != __preinit_array_end; ++f) (*f)();
  for (auto* f = __init_array_start; f != __init_array_end; ++f) (*f)();
  main();
  for (;;) __asm volatile("wfi");
}

extern "C" void Default_Handler() { apprentice::mps2::onFault(); }

// Exceptions 1-15 of ARMv7-M; the board's peripherals' interrupts are not used.
__attribute__((section(".vectors"), used)) void (*const g_vectors[16])() = {
    reinterpret_cast<void (*)()>(__stack_top),
    Reset_Handler,
    Default_Handler,  // NMI
    Default_Handler,  // HardFault
    Default_Handler,  // MemManage
    Default_Handler,  // BusFault
    Default_Handler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMonitor
    nullptr,
    Default_Handler,  // PendSV
    SysTick_Handler,
};

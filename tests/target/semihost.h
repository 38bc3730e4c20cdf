// Output and exit of the test image through Arm semihosting (the emulator or a debug probe
// serves the calls): no newlib system calls, no heap, no printf.
#pragma once
#include <stdint.h>

namespace apprentice::target_test {

/// Writes a NUL-terminated string to the host's console (SYS_WRITE0).
void write(const char* s);
/// Writes an integer in decimal.
void writeInt(int64_t v);
/// Writes v with `decimals` digits after the point (|v| below 9e15 / 10^decimals).
void writeFixed(double v, int decimals);
/// Stops the emulator with the exit code (SYS_EXIT_EXTENDED); does not return.
[[noreturn]] void exit(int code);

}  // namespace apprentice::target_test

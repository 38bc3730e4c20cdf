#include "tests/target/semihost.h"

namespace apprentice::target_test {

namespace {

constexpr uint32_t kSysWrite0 = 0x04, kSysExitExtended = 0x20;
constexpr uint32_t kAdpStoppedApplicationExit = 0x20026;

uint32_t call(uint32_t op, const void* arg) {
  register uint32_t r0 __asm("r0") = op;
  register const void* r1 __asm("r1") = arg;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void write(const char* s) { call(kSysWrite0, s); }

void writeInt(int64_t v) {
  char buf[24];
  char* p = buf + sizeof(buf);
  *--p = '\0';
  const bool negative = v < 0;
  uint64_t u = negative ? 0 - static_cast<uint64_t>(v) : static_cast<uint64_t>(v);
  do {
    *--p = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0);
  if (negative) *--p = '-';
  write(p);
}

void writeFixed(double v, int decimals) {
  if (v != v) {
    write("nan");
    return;
  }
  int64_t scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const bool negative = v < 0;
  const int64_t scaled = static_cast<int64_t>((negative ? -v : v) * static_cast<double>(scale) + 0.5);
  if (negative) write("-");
  writeInt(scaled / scale);
  if (decimals == 0) return;
  write(".");
  char digits[20];
  int64_t frac = scaled % scale;
  for (int i = decimals - 1; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  digits[decimals] = '\0';
  write(digits);
}

void exit(int code) {
  const uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<uint32_t>(code)};
  for (;;) call(kSysExitExtended, block);
}

}  // namespace apprentice::target_test

// CRC-32 with the IEEE 802.3 polynomial (reflected 0xEDB88320), exactly as zlib's crc32():
// crc32("123456789") == 0xCBF43926. Table-driven; the 1 KiB table is constant (flash).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace apprentice::wire {

/// CRC-32 of p[0, n), continuing from crc, the CRC of the bytes before (0 to start), so
/// crc32(b, nb, crc32(a, na)) == CRC of a followed by b, as zlib's crc32(crc, p, n).
uint32_t crc32(const uint8_t* p, size_t n, uint32_t crc = 0);

}  // namespace apprentice::wire

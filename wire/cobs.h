// Consistent Overhead Byte Stuffing (Cheshire and Baker, 1999): removes every 0x00 from a
// payload so 0x00 can delimit frames on the link (DESIGN.md "The link"). The encoding is the
// one on Wikipedia's "Consistent Overhead Byte Stuffing" page: a block of 254 non-zero bytes
// (code 0xFF) that ends the input is not followed by an extra 0x01.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace apprentice::wire {

/// Worst-case COBS encoded size of n payload bytes, not counting the 0x00 delimiter: one
/// code byte per started run of 254 bytes (n + ceil(n / 254)), and 1 for an empty input.
/// Exact: a payload without zeros reaches it.
constexpr size_t cobsMaxEncodedSize(size_t n) { return n == 0 ? 1 : n + (n + 253) / 254; }

/// Encodes in[0, n) into out[0, cap) without the trailing 0x00 delimiter and returns the
/// number of bytes written, which is always >= 1 (an empty input encodes as {0x01}).
/// Returns 0 when cap is too small; out's contents are unspecified then. in and out must not
/// overlap. No allocation, bounded by n.
size_t cobsEncode(const uint8_t* in, size_t n, uint8_t* out, size_t cap);

/// COBS encoding as a stream of input bytes into out[0, cap), without the 0x00 delimiter:
/// push() every byte, then finish(). For encoders whose input is not in one buffer (a
/// payload followed by its CRC). No allocation.
class CobsEncoder {
 public:
  CobsEncoder(uint8_t* out, size_t cap) : out_(out), cap_(cap) {}
  /// Encodes one input byte; more: another input byte follows this one. False (and nothing
  /// more is written) once out is full.
  bool push(uint8_t byte, bool more);
  /// Closes the last block and returns the encoded length, or 0 if out was too small.
  size_t finish();

 private:
  /// False (for good) once out has no byte left.
  bool room();

  uint8_t* out_;
  size_t cap_;
  size_t code_idx_ = 0;  // where the current block's code byte goes
  size_t o_ = 1;         // next output byte
  uint8_t code_ = 1;     // 1 + data bytes in the current block
  bool full_ = false;
};

/// Decodes one encoded frame in[0, n) (without its 0x00 delimiter) into out[0, cap) and
/// returns the decoded length. Returns 0 when the input is malformed (n == 0, a 0x00 byte
/// inside it, or a code byte that points past its end) or when the decoded bytes would not
/// fit in cap. The one valid encoding of an empty payload, {0x01}, also returns 0; the link's
/// frames always carry at least 4 CRC bytes so this is never ambiguous there. in and out must
/// not overlap.
size_t cobsDecode(const uint8_t* in, size_t n, uint8_t* out, size_t cap);

}  // namespace apprentice::wire

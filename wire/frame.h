// Link framing (DESIGN.md "The link"):
//   frame = COBS( payload || CRC-32(payload), little-endian ) || 0x00
// where payload is one serialized Envelope. The same frame goes over TCP and serial lines.
// Everything here is fixed-size and allocation-free; the host reuses it unchanged (with a
// larger capacity for the sim endpoint's libprotobuf messages).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "wire/cobs.h"
#include "proto/link.npb.h"

namespace apprentice::wire {

/// Bytes of the CRC-32 trailer inside a frame (before COBS).
constexpr size_t kCrcSize = 4;
/// Largest serialized Envelope, as nanopb computes it from link.proto + link.options.
constexpr size_t kMaxEnvelopeSize = apprentice_link_Envelope_size;
/// Largest frame a payload of n bytes can become on the wire, delimiter included.
constexpr size_t maxFrameSizeFor(size_t payload_n) {
  return cobsMaxEncodedSize(payload_n + kCrcSize) + 1;
}
/// Largest frame on the firmware link, 0x00 delimiter included.
constexpr size_t kMaxFrameSize = maxFrameSizeFor(kMaxEnvelopeSize);

static_assert(kMaxEnvelopeSize == apprentice_link_Envelope_size,
              "kMaxEnvelopeSize must follow the generated Envelope bound");
static_assert(kMaxEnvelopeSize >= apprentice_link_ModelChunk_size &&
                  kMaxEnvelopeSize >= apprentice_link_Telemetry_size &&
                  kMaxEnvelopeSize >= apprentice_link_Status_size &&
                  kMaxEnvelopeSize >= apprentice_link_Hello_size,
              "every body must fit in an Envelope");
static_assert(kMaxFrameSize ==
                  apprentice_link_Envelope_size + kCrcSize +
                      (apprentice_link_Envelope_size + kCrcSize + 253) / 254 + 1,
              "kMaxFrameSize = COBS worst case of Envelope + CRC, plus the delimiter");
static_assert(kMaxFrameSize < 1024, "a frame must fit a small UART DMA buffer");

/// Largest SimRequest or SimResponse on the simulator's sim endpoint (host side only, same
/// framing): a 640 x 480 camera frame with room to spare.
constexpr size_t kMaxSimMessageSize = 4 * 1024 * 1024;

/// Writes the whole frame for payload[0, n) into out[0, cap): COBS of payload and its
/// CRC-32 (little-endian), then 0x00. Returns the frame length, or 0 if cap is too small.
/// Needs cap >= maxFrameSizeFor(n) to be sure to succeed.
size_t encodeFrame(const uint8_t* payload, size_t n, uint8_t* out, size_t cap);

/// What the decoder has seen, one counter per outcome; every completed non-empty frame
/// lands in exactly one of them.
struct FrameCounters {
  uint32_t frames_ok = 0;  ///< CRC-checked payloads handed out
  uint32_t bad_cobs = 0;   ///< frame ended inside a COBS block
  uint32_t bad_crc = 0;    ///< CRC-32 did not match
  uint32_t oversize = 0;   ///< payload larger than the capacity; dropped up to its 0x00
  uint32_t truncated = 0;  ///< fewer than kCrcSize bytes after COBS decoding
};

/// Result of feeding one byte to a FrameDecoder.
enum class FrameEvent : uint8_t {
  kNone = 0,   ///< inside a frame, or an empty frame (0x00 0x00 is a harmless resync)
  kFrame,      ///< a frame with a good CRC ended: payload() / size() hold it
  kBadCobs,
  kBadCrc,
  kOversize,
  kTruncated,
};

/// A streaming frame decoder over caller-provided storage. Feed it the received bytes one
/// at a time; it decodes COBS as the bytes arrive (no second buffer) and checks the CRC at
/// each 0x00. Bounded work per byte, no allocation.
class FrameDecoderBase {
 public:
  FrameDecoderBase(const FrameDecoderBase&) = delete;
  FrameDecoderBase& operator=(const FrameDecoderBase&) = delete;

  /// Feeds one received byte. On FrameEvent::kFrame, payload()[0, size()) is the payload
  /// with the CRC removed, valid until the next push().
  FrameEvent push(uint8_t byte);
  /// The payload of the frame push() just reported.
  const uint8_t* payload() const { return buf_; }
  /// Its length in bytes (CRC excluded).
  size_t size() const { return size_; }
  /// Largest payload accepted (CRC excluded).
  size_t maxPayload() const { return cap_ - kCrcSize; }
  const FrameCounters& counters() const { return counters_; }
  /// Forgets a partial frame (e.g. when the peer reconnects). Counters are kept.
  void reset();

 protected:
  /// buf must hold capacity bytes: the largest payload plus kCrcSize.
  FrameDecoderBase(uint8_t* buf, size_t capacity) : buf_(buf), cap_(capacity) {}

 private:
  FrameEvent finish();
  uint8_t* buf_;
  size_t cap_;
  size_t len_ = 0;         // decoded bytes so far
  size_t size_ = 0;        // last good payload length
  uint8_t remaining_ = 0;  // data bytes left in the current COBS block
  bool pending_zero_ = false;  // the current block implies a 0x00 if another block follows
  bool started_ = false;   // any byte since the last delimiter
  bool dropping_ = false;  // oversize: skip to the next 0x00
  FrameCounters counters_;
};

/// A FrameDecoder for payloads of up to kMaxPayload bytes, storage inside.
template <size_t kMaxPayload>
class FrameDecoderN final : public FrameDecoderBase {
 public:
  FrameDecoderN() : FrameDecoderBase(storage_, sizeof(storage_)) {}

 private:
  uint8_t storage_[kMaxPayload + kCrcSize];
};

/// The firmware link's decoder: payloads up to one Envelope.
using FrameDecoder = FrameDecoderN<kMaxEnvelopeSize>;

}  // namespace apprentice::wire

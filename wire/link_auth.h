// The authenticated link (docs/link.md "Authenticated link"): a pre-shared key, an
// HMAC-SHA-256 tag over every frame's envelope, session keys bound to a nonce from each side,
// and the sequence-number window that refuses replayed and reordered envelopes. The frame
// itself stays COBS(payload || CRC-32) || 0x00; only the payload changes:
//
//   payload = 0x00 || key_id || envelope || tag[16]
//   tag     = first 16 bytes of HMAC-SHA-256(K, direction || key_id || envelope)
//
// A protobuf envelope never starts with 0x00 (field number 0 does not exist), so the first
// byte tells an authenticated payload from a plain one. key_id 1 is the hello key
// K_hello = HMAC(PSK, "apprentice link hello v1"), used by the host's Hello only; key_id 2 is
// the session key K_s = HMAC(PSK, "apprentice link session v1" || host_nonce || fw_nonce),
// used for everything else, both ways. direction is 'H' from host to firmware, 'F' back.
// Fixed-size, no heap: firmware, simulator and host run this same code.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "wire/frame.h"
#include "wire/sha256.h"

namespace apprentice::wire {

constexpr size_t kLinkKeyMinSize = 16;  ///< shortest pre-shared key accepted (128 bits)
constexpr size_t kLinkKeyMaxSize = 64;  ///< longest pre-shared key accepted (one block)
constexpr size_t kNonceSize = 16;       ///< bytes of Hello.nonce on an authenticated link
constexpr size_t kTagSize = 16;         ///< bytes of the truncated HMAC tag
constexpr uint8_t kAuthMarker = 0x00;   ///< first payload byte of an authenticated frame
constexpr size_t kAuthOverhead = 2 + kTagSize;  ///< marker, key_id and tag
/// Largest payload of a frame on the link: an envelope, authenticated.
constexpr size_t kMaxLinkPayload = kMaxEnvelopeSize + kAuthOverhead;
/// Largest authenticated frame on the wire, delimiter included.
constexpr size_t kMaxAuthFrameSize = maxFrameSizeFor(kMaxLinkPayload);
static_assert(kMaxAuthFrameSize < 1024, "an authenticated frame must fit a small UART DMA buffer");

enum class KeyId : uint8_t { kHello = 1, kSession = 2 };
enum class Direction : uint8_t { kHostToFirmware = 'H', kFirmwareToHost = 'F' };

/// What openPayload() made of a payload.
enum class AuthResult : uint8_t {
  kOk = 0,
  kPlain,      ///< not authenticated (does not start with kAuthMarker)
  kMalformed,  ///< too short for marker, key_id and tag, or an unknown key_id
  kNoSession,  ///< a session-key frame before a session was started
  kBadTag,     ///< the tag does not match: another key, or altered bytes
};

/// The keys of one end of an authenticated link.
class LinkKeys {
 public:
  /// Sets the pre-shared key (kLinkKeyMinSize to kLinkKeyMaxSize bytes; false otherwise)
  /// and derives the hello key. Ends any session.
  bool setPsk(const uint8_t* psk, size_t n);
  bool hasPsk() const { return has_psk_; }
  /// Derives the session key from both sides' nonces.
  void startSession(const uint8_t host_nonce[kNonceSize], const uint8_t fw_nonce[kNonceSize]);
  void endSession() { has_session_ = false; }
  bool hasSession() const { return has_session_; }

  /// Writes the authenticated payload of envelope env[0, n) under key id into out[0, cap);
  /// returns its length, or 0 when cap is too small or the key is missing.
  size_t seal(KeyId id, Direction dir, const uint8_t* env, size_t n, uint8_t* out, size_t cap);
  /// Checks an authenticated payload that came from direction dir; on kOk, *env and *env_n
  /// are the envelope inside it and *id its key id.
  AuthResult open(Direction dir, const uint8_t* payload, size_t n, const uint8_t** env, size_t* env_n,
                  KeyId* id);

 private:
  void tag(KeyId id, Direction dir, const uint8_t* env, size_t n, uint8_t out[kTagSize]);
  uint8_t psk_[kLinkKeyMaxSize] = {};
  size_t psk_n_ = 0;
  HmacSha256 hello_, session_;
  bool has_psk_ = false, has_session_ = false;
};

/// True when payload[0, n) is an authenticated one (starts with kAuthMarker).
inline bool isAuthenticated(const uint8_t* payload, size_t n) { return n > 0 && payload[0] == kAuthMarker; }

/// The receiver's record of the sequence numbers it accepted in a session: an envelope is
/// fresh only when its seq was not accepted before and is no older than the newest accepted
/// one. The last 64 are remembered, to tell a replay from a reorder.
class ReplayWindow {
 public:
  enum class Verdict : uint8_t { kFresh, kReplayed, kReordered };
  void reset() {
    newest_ = 0;
    seen_ = 0;
  }
  Verdict check(uint32_t seq) const;
  /// Records seq as accepted (after check() said kFresh).
  void accept(uint32_t seq);
  uint32_t newest() const { return newest_; }

 private:
  uint32_t newest_ = 0;  // 0: nothing accepted yet (seq starts at 1)
  uint64_t seen_ = 0;    // bit i: newest_ - i was accepted
};

}  // namespace apprentice::wire

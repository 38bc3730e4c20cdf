// SHA-256 (FIPS 180-4) and HMAC-SHA-256 (RFC 2104), for the authenticated link. Streaming,
// fixed-size state, no heap: the firmware, the simulator and the host run the same code.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace apprentice::wire {

constexpr size_t kSha256Size = 32;       ///< bytes of a digest
constexpr size_t kSha256BlockSize = 64;  ///< bytes of a compression block

class Sha256 {
 public:
  Sha256() { reset(); }
  void reset();
  void update(const uint8_t* p, size_t n);
  /// Writes the digest of everything given since reset() and resets.
  void finish(uint8_t out[kSha256Size]);

 private:
  void compress(const uint8_t block[kSha256BlockSize]);
  uint32_t h_[8];
  uint8_t buf_[kSha256BlockSize];
  size_t buf_len_ = 0;
  uint64_t total_ = 0;  // bytes
};

/// SHA-256 of p[0, n).
void sha256(const uint8_t* p, size_t n, uint8_t out[kSha256Size]);

/// HMAC-SHA-256 under one key, streaming: init(key), update(...)*, finish(). The key's
/// padded inner and outer blocks are kept, so one HmacSha256 serves many messages.
class HmacSha256 {
 public:
  HmacSha256() = default;
  HmacSha256(const uint8_t* key, size_t n) { setKey(key, n); }
  /// Any key length (a key longer than a block is hashed first, as RFC 2104 says).
  void setKey(const uint8_t* key, size_t n);
  /// Starts a message under the key.
  void begin();
  void update(const uint8_t* p, size_t n) { inner_.update(p, n); }
  /// The MAC of the message since begin().
  void finish(uint8_t out[kSha256Size]);

 private:
  uint8_t ipad_[kSha256BlockSize] = {};
  uint8_t opad_[kSha256BlockSize] = {};
  Sha256 inner_;
};

/// HMAC-SHA-256 of msg[0, n) under key[0, key_n).
void hmacSha256(const uint8_t* key, size_t key_n, const uint8_t* msg, size_t n, uint8_t out[kSha256Size]);

/// Compares a[0, n) and b[0, n) in time that depends on n only (tags, keys).
bool equalConstantTime(const uint8_t* a, const uint8_t* b, size_t n);

}  // namespace apprentice::wire

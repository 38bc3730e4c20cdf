#include "wire/link_auth.h"

#include <string.h>

namespace apprentice::wire {
namespace {

const char kHelloLabel[] = "apprentice link hello v1";
const char kSessionLabel[] = "apprentice link session v1";

}  // namespace

bool LinkKeys::setPsk(const uint8_t* psk, size_t n) {
  has_session_ = false;
  has_psk_ = false;
  if (psk == nullptr || n < kLinkKeyMinSize || n > kLinkKeyMaxSize) return false;
  memcpy(psk_, psk, n);
  psk_n_ = n;
  uint8_t k[kSha256Size];
  hmacSha256(psk_, psk_n_, reinterpret_cast<const uint8_t*>(kHelloLabel), sizeof(kHelloLabel) - 1, k);
  hello_.setKey(k, sizeof(k));
  has_psk_ = true;
  return true;
}

void LinkKeys::startSession(const uint8_t host_nonce[kNonceSize], const uint8_t fw_nonce[kNonceSize]) {
  HmacSha256 h(psk_, psk_n_);
  h.update(reinterpret_cast<const uint8_t*>(kSessionLabel), sizeof(kSessionLabel) - 1);
  h.update(host_nonce, kNonceSize);
  h.update(fw_nonce, kNonceSize);
  uint8_t k[kSha256Size];
  h.finish(k);
  session_.setKey(k, sizeof(k));
  has_session_ = true;
}

void LinkKeys::tag(KeyId id, Direction dir, const uint8_t* env, size_t n, uint8_t out[kTagSize]) {
  HmacSha256& h = id == KeyId::kHello ? hello_ : session_;
  const uint8_t head[2] = {static_cast<uint8_t>(dir), static_cast<uint8_t>(id)};
  h.begin();
  h.update(head, sizeof(head));
  h.update(env, n);
  uint8_t full[kSha256Size];
  h.finish(full);
  memcpy(out, full, kTagSize);
}

size_t LinkKeys::seal(KeyId id, Direction dir, const uint8_t* env, size_t n, uint8_t* out, size_t cap) {
  if (!has_psk_ || (id == KeyId::kSession && !has_session_)) return 0;
  if (cap < n + kAuthOverhead) return 0;
  out[0] = kAuthMarker;
  out[1] = static_cast<uint8_t>(id);
  memmove(out + 2, env, n);
  tag(id, dir, out + 2, n, out + 2 + n);
  return n + kAuthOverhead;
}

AuthResult LinkKeys::open(Direction dir, const uint8_t* payload, size_t n, const uint8_t** env,
                          size_t* env_n, KeyId* id) {
  if (!isAuthenticated(payload, n)) return AuthResult::kPlain;
  if (n < kAuthOverhead) return AuthResult::kMalformed;
  if (payload[1] != static_cast<uint8_t>(KeyId::kHello) && payload[1] != static_cast<uint8_t>(KeyId::kSession))
    return AuthResult::kMalformed;
  const KeyId key = static_cast<KeyId>(payload[1]);
  if (!has_psk_) return AuthResult::kBadTag;
  if (key == KeyId::kSession && !has_session_) return AuthResult::kNoSession;
  const size_t body = n - kAuthOverhead;
  uint8_t expect[kTagSize];
  tag(key, dir, payload + 2, body, expect);
  if (!equalConstantTime(expect, payload + 2 + body, kTagSize)) return AuthResult::kBadTag;
  *env = payload + 2;
  *env_n = body;
  *id = key;
  return AuthResult::kOk;
}

ReplayWindow::Verdict ReplayWindow::check(uint32_t seq) const {
  if (seq > newest_) return Verdict::kFresh;
  const uint32_t age = newest_ - seq;
  if (seq == 0 || age >= 64) return Verdict::kReplayed;  // too old to tell: refuse as a replay
  return (seen_ >> age) & 1u ? Verdict::kReplayed : Verdict::kReordered;
}

void ReplayWindow::accept(uint32_t seq) {
  if (seq > newest_) {
    const uint32_t shift = seq - newest_;
    seen_ = shift >= 64 ? 0 : seen_ << shift;
    newest_ = seq;
    seen_ |= 1u;
  } else {
    const uint32_t age = newest_ - seq;
    if (age < 64) seen_ |= uint64_t(1) << age;
  }
}

}  // namespace apprentice::wire

#include "firmware/core/link_session.h"

#include <string.h>

#include "proto/schema_hash.h"

namespace apprentice::fw {

FirmwareConfig defaultFirmwareConfig() {
  return {proto::kProtocolVersion, proto::kSchemaHash, proto::kFixtureSchemaHash};
}

void copyText(char* dst, size_t cap, const char* src) {
  size_t n = strlen(src);
  if (n >= cap) n = cap - 1;
  memcpy(dst, src, n);
  dst[n] = '\0';
}

LinkSession::LinkSession(hal::ByteLink& link, const hal::Clock& clock, const FirmwareConfig& config,
                         const char* board, uint32_t devices, hal::Random* random)
    : endpoint_(link), clock_(clock), config_(config), board_(board), devices_(devices), random_(random),
      last_rx_us_(clock.micros()) {
  if (config_.link_key_size > 0) endpoint_.setKey(config_.link_key, config_.link_key_size);
}

bool LinkSession::receive(apprentice_link_Envelope& out) {
  const bool got = endpoint_.poll(out);
  if (const char* why = endpoint_.takeRefusal()) refuse(why);
  if (!got) return false;
  last_rx_us_ = clock_.micros();
  return true;
}

void LinkSession::refuse(const char* why) {
  const uint64_t now = clock_.micros();
  if (refused_before_ && now - last_refusal_us_ < kRefusalPeriod_us) return;
  refused_before_ = true;
  last_refusal_us_ = now;
  auto& r = message(apprentice_link_Envelope_hello_tag).body.hello;
  r.protocol_version = config_.protocol_version;
  r.schema_hash = config_.schema_hash;
  r.devices = devices_;
  copyText(r.board, sizeof(r.board), board_);
  r.accepted = false;
  copyText(r.reason, sizeof(r.reason), why);
  endpoint_.sendPlain(tx_);
}

bool LinkSession::answerAuthenticated(apprentice_link_Hello& r, const apprentice_link_Hello& h) {
  if (h.nonce.size != wire::kNonceSize) {
    copyText(r.reason, sizeof(r.reason), "refused: an authenticated Hello needs a 16-byte nonce");
    return false;
  }
  const bool repeated = endpoint_.hasSession() && memcmp(h.nonce.bytes, host_nonce_, wire::kNonceSize) == 0;
  if (!repeated) {
    if (random_ == nullptr || !random_->fill(fw_nonce_, wire::kNonceSize)) {
      copyText(r.reason, sizeof(r.reason), "refused: this board has no random source for the link's nonces");
      return false;
    }
    memcpy(host_nonce_, h.nonce.bytes, wire::kNonceSize);
    endpoint_.startSession(host_nonce_, fw_nonce_);
  }
  r.nonce.size = wire::kNonceSize;
  memcpy(r.nonce.bytes, fw_nonce_, wire::kNonceSize);
  return true;
}

bool LinkSession::newPeer() {
  if (endpoint_.connections() == connections_seen_) return false;
  connections_seen_ = endpoint_.connections();
  handshaken_ = false;
  for (Answer& a : answers_) a.seq = 0;  // seq numbers start again with the new peer
  return true;
}

bool LinkSession::answerHello(const apprentice_link_Hello& h) {
  auto& r = message(apprentice_link_Envelope_hello_tag).body.hello;
  r.protocol_version = config_.protocol_version;
  r.schema_hash = config_.schema_hash;
  r.devices = devices_;
  copyText(r.board, sizeof(r.board), board_);
  r.accepted = h.protocol_version == config_.protocol_version && h.schema_hash == config_.schema_hash;
  if (!r.accepted) {
    if (h.protocol_version != config_.protocol_version)
      copyText(r.reason, sizeof(r.reason), "refused: protocol version differs from firmware's");
    else
      copyText(r.reason, sizeof(r.reason),
               "refused: schema hash differs: host and firmware built from different link.proto");
  }
  if (r.accepted && authenticated()) r.accepted = answerAuthenticated(r, h);
  handshaken_ = r.accepted;
  if (authenticated() && !handshaken_) {
    // The host cannot read the session (there is none): refuse in plain.
    endpoint_.endSession();
    endpoint_.sendPlain(tx_);
  } else {
    send();
  }
  return handshaken_;
}

bool LinkSession::ackAgain(uint32_t seq) {
  if (seq == 0) return false;
  for (const Answer& a : answers_) {
    if (a.seq != seq) continue;
    auto& m = message(apprentice_link_Envelope_command_ack_tag).body.command_ack;
    m.command_seq = seq;
    m.result = a.result;
    copyText(m.detail, sizeof(m.detail), a.detail);
    send();
    return true;
  }
  return false;
}

void LinkSession::ack(uint32_t seq, apprentice_link_Result result, const char* detail) {
  Answer& log = answers_[next_answer_];
  next_answer_ = (next_answer_ + 1) % kCommandLog;
  log.seq = seq;
  log.result = result;
  copyText(log.detail, sizeof(log.detail), detail);
  auto& a = message(apprentice_link_Envelope_command_ack_tag).body.command_ack;
  a.command_seq = seq;
  a.result = result;
  copyText(a.detail, sizeof(a.detail), detail);
  send();
}

void LinkSession::sendFault(apprentice_link_FaultCode code, int joint, double value, const char* detail) {
  if (!handshaken_) return;
  auto& f = message(apprentice_link_Envelope_fault_tag).body.fault;
  f.code = code;
  f.joint = static_cast<uint32_t>(joint);
  f.value = static_cast<float>(value);
  f.time_us = clock_.micros();
  copyText(f.detail, sizeof(f.detail), detail);
  send();
}

apprentice_link_Envelope& LinkSession::message(pb_size_t tag) {
  tx_ = apprentice_link_Envelope_init_zero;
  tx_.which_body = tag;
  return tx_;
}

}  // namespace apprentice::fw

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
                         const char* board, uint32_t devices)
    : endpoint_(link), clock_(clock), config_(config), board_(board), devices_(devices),
      last_rx_us_(clock.micros()) {}

bool LinkSession::receive(apprentice_link_Envelope& out) {
  if (!endpoint_.poll(out)) return false;
  last_rx_us_ = clock_.micros();
  return true;
}

bool LinkSession::newPeer() {
  if (endpoint_.connections() == connections_seen_) return false;
  connections_seen_ = endpoint_.connections();
  handshaken_ = false;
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
  handshaken_ = r.accepted;
  send();
  return handshaken_;
}

void LinkSession::ack(uint32_t seq, apprentice_link_Result result, const char* detail) {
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

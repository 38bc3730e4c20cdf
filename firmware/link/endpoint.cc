#include "firmware/link/endpoint.h"

#include <pb_decode.h>
#include <pb_encode.h>

namespace apprentice::fw {

LinkEndpoint::LinkEndpoint(hal::ByteLink& link) : link_(link) {}

bool LinkEndpoint::setKey(const uint8_t* psk, size_t n) {
  keyed_ = true;
  window_.reset();
  return keys_.setPsk(psk, n);
}

void LinkEndpoint::refuse(uint32_t& counter, const char* why) {
  ++counter;
  refusal_ = why;
}

bool LinkEndpoint::decodeEnvelope(const uint8_t* p, size_t n, apprentice_link_Envelope& out) {
  out = apprentice_link_Envelope_init_zero;
  pb_istream_t in = pb_istream_from_buffer(p, n);
  if (!pb_decode(&in, apprentice_link_Envelope_fields, &out)) {
    ++counters_.decode_error;
    return false;
  }
  return true;
}

bool LinkEndpoint::decodeFrame(apprentice_link_Envelope& out) {
  const uint8_t* p = decoder_.payload();
  size_t n = decoder_.size();
  last_hello_key_ = false;
  if (!keyed_) {
    if (wire::isAuthenticated(p, n)) {
      refuse(counters_.auth_unexpected, "refused: this firmware has no link key; connect without --key");
      return false;
    }
    if (n > wire::kMaxEnvelopeSize) {
      ++counters_.oversize;
      return false;
    }
    if (!decodeEnvelope(p, n, out)) return false;
  } else {
    wire::KeyId id{};
    switch (keys_.open(wire::Direction::kHostToFirmware, p, n, &p, &n, &id)) {
      case wire::AuthResult::kOk: break;
      case wire::AuthResult::kPlain:
        refuse(counters_.auth_missing,
               "refused: this firmware requires an authenticated link; give the host --key FILE");
        return false;
      case wire::AuthResult::kNoSession:
        refuse(counters_.auth_failed, "refused: no authenticated session; say Hello first");
        return false;
      default:
        refuse(counters_.auth_failed,
               keys_.hasPsk() ? "refused: link authentication failed: the host's key is not this firmware's"
                              : "refused: this firmware's link key is invalid");
        return false;
    }
    if (!decodeEnvelope(p, n, out)) return false;
    if (id == wire::KeyId::kHello) {
      // The hello key opens a Hello and nothing else; its seq belongs to no session yet.
      if (out.which_body != apprentice_link_Envelope_hello_tag) {
        refuse(counters_.auth_failed, "refused: only a Hello may come under the hello key");
        return false;
      }
      last_hello_key_ = true;
    } else {
      switch (window_.check(out.seq)) {
        case wire::ReplayWindow::Verdict::kFresh: window_.accept(out.seq); break;
        case wire::ReplayWindow::Verdict::kReplayed: ++counters_.replayed; return false;
        case wire::ReplayWindow::Verdict::kReordered: ++counters_.reordered; return false;
      }
    }
  }
  last_peer_seq_ = out.seq;
  // nanopb skips fields it does not know, so a body from a newer schema leaves which_body 0.
  if (out.which_body == 0) {
    ++counters_.unknown_body;
    return false;
  }
  ++counters_.frames_ok;
  return true;
}

void LinkEndpoint::startSession(const uint8_t host_nonce[wire::kNonceSize],
                                const uint8_t fw_nonce[wire::kNonceSize]) {
  keys_.startSession(host_nonce, fw_nonce);
  window_.reset();
}

void LinkEndpoint::noteConnection(bool now_connected) {
  // A new peer: forget the old one's partial frame, seq and session before any of its bytes
  // are used.
  if (now_connected && !was_connected_) {
    ++connections_;
    decoder_.reset();
    last_peer_seq_ = 0;
    keys_.endSession();
    window_.reset();
  }
  was_connected_ = now_connected;
}

bool LinkEndpoint::poll(apprentice_link_Envelope& out) {
  int reads = 0;
  for (;;) {
    while (rx_pos_ < rx_len_) {
      switch (decoder_.push(rx_[rx_pos_++])) {
        case wire::FrameEvent::kNone: break;
        case wire::FrameEvent::kFrame:
          if (decodeFrame(out)) return true;
          break;
        case wire::FrameEvent::kBadCobs: ++counters_.bad_cobs; break;
        case wire::FrameEvent::kBadCrc: ++counters_.bad_crc; break;
        case wire::FrameEvent::kOversize: ++counters_.oversize; break;
        case wire::FrameEvent::kTruncated: ++counters_.truncated; break;
      }
    }
    if (reads >= kMaxReadsPerPoll) return false;
    ++reads;
    // rx_ is empty here, so a peer change seen around this read never mixes two peers' bytes.
    noteConnection(link_.connected());
    rx_pos_ = 0;
    rx_len_ = link_.read(rx_, sizeof(rx_));
    if (rx_len_ > sizeof(rx_)) rx_len_ = 0;  // a misbehaving backend must not overrun rx_
    noteConnection(link_.connected());
    if (rx_len_ == 0) return false;
  }
}

bool LinkEndpoint::send(apprentice_link_Envelope& env) { return sendFrame(env, !keyed_); }

bool LinkEndpoint::sendPlain(apprentice_link_Envelope& env) { return sendFrame(env, true); }

bool LinkEndpoint::sendFrame(apprentice_link_Envelope& env, bool plain) {
  if (!link_.connected()) return false;
  if (!plain && !keys_.hasSession()) return false;
  env.seq = ++seq_;
  env.ack = last_peer_seq_;
  // The envelope is encoded where a sealed payload has it, after the marker and key id.
  uint8_t* body = tx_payload_ + 2;
  pb_ostream_t os = pb_ostream_from_buffer(body, wire::kMaxEnvelopeSize);
  if (!pb_encode(&os, apprentice_link_Envelope_fields, &env)) {
    ++counters_.tx_dropped;
    return false;
  }
  const uint8_t* payload = body;
  size_t payload_n = os.bytes_written;
  if (!plain) {
    payload_n = keys_.seal(wire::KeyId::kSession, wire::Direction::kFirmwareToHost, body, os.bytes_written,
                           tx_payload_, sizeof(tx_payload_));
    payload = tx_payload_;
  }
  const size_t n = payload_n == 0 ? 0 : wire::encodeFrame(payload, payload_n, tx_frame_, sizeof(tx_frame_));
  if (n == 0 || link_.writable() < n) {
    ++counters_.tx_dropped;
    return false;
  }
  if (link_.write(tx_frame_, n) != n) {
    // The backend broke its writable() promise; the peer resyncs at the next 0x00.
    ++counters_.tx_dropped;
    return false;
  }
  ++counters_.tx_frames;
  return true;
}

}  // namespace apprentice::fw

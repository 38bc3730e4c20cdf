#include "firmware/link/endpoint.h"

#include <pb_decode.h>
#include <pb_encode.h>

namespace apprentice::fw {

LinkEndpoint::LinkEndpoint(hal::ByteLink& link) : link_(link) {}

bool LinkEndpoint::decodeFrame(apprentice_link_Envelope& out) {
  out = apprentice_link_Envelope_init_zero;
  pb_istream_t in = pb_istream_from_buffer(decoder_.payload(), decoder_.size());
  if (!pb_decode(&in, apprentice_link_Envelope_fields, &out)) {
    ++counters_.decode_error;
    return false;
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

void LinkEndpoint::noteConnection(bool now_connected) {
  // A new peer: forget the old one's partial frame and seq before any of its bytes are used.
  if (now_connected && !was_connected_) {
    ++connections_;
    decoder_.reset();
    last_peer_seq_ = 0;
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

bool LinkEndpoint::send(apprentice_link_Envelope& env) {
  if (!link_.connected()) return false;
  env.seq = ++seq_;
  env.ack = last_peer_seq_;
  pb_ostream_t os = pb_ostream_from_buffer(tx_payload_, sizeof(tx_payload_));
  if (!pb_encode(&os, apprentice_link_Envelope_fields, &env)) {
    ++counters_.tx_dropped;
    return false;
  }
  const size_t n = wire::encodeFrame(tx_payload_, os.bytes_written, tx_frame_, sizeof(tx_frame_));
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

// The firmware's end of the link: turns bytes from a hal::ByteLink into nanopb Envelopes and
// back, numbering what it sends and counting everything it had to drop (LinkCounters, shown
// in Status). No heap: every buffer is a fixed-size member.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "wire/frame.h"
#include "hal/byte_link.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

class LinkEndpoint {
 public:
  /// The link must outlive the endpoint.
  explicit LinkEndpoint(hal::ByteLink& link);
  LinkEndpoint(const LinkEndpoint&) = delete;
  LinkEndpoint& operator=(const LinkEndpoint&) = delete;

  /// Reads what the link has and returns true with the next valid Envelope in out; call it
  /// until it returns false. Garbage, bad frames and undecodable or bodiless envelopes are
  /// dropped and counted. Bounded work per call: at most kMaxReadsPerPoll reads of kRxChunk
  /// bytes, so false means "nothing more now" (the link is empty or this call's budget is
  /// spent; the rest is handled by the next call). When the link gets a new peer
  /// (connected() goes false then true, checked around every read) a partial frame and the
  /// old peer's seq are forgotten.
  bool poll(apprentice_link_Envelope& out);

  /// Sets env.seq to the next number of this endpoint's own counter (1, 2, ...; every call
  /// uses one, so a gap in seq at the peer means a frame was lost) and env.ack to
  /// lastPeerSeq(), encodes it and writes the whole frame, or nothing: if writable() is
  /// smaller than the frame, or the envelope does not encode (a count over its bound),
  /// tx_dropped is counted and false returned. Returns false without counting while the
  /// link has no peer (connected() is false).
  bool send(apprentice_link_Envelope& env);

  /// What was received and dropped, by reason (Status.link).
  const apprentice_link_LinkCounters& counters() const { return counters_; }
  /// For the core: a valid Envelope whose body it does not serve (e.g. a Telemetry).
  void countUnknownBody() { ++counters_.unknown_body; }
  /// For the core: a command that arrived before a matching Hello.
  void countNotHandshaken() { ++counters_.not_handshaken; }
  /// seq of the last valid Envelope from the peer (0 before the first); sent back as ack.
  uint32_t lastPeerSeq() const { return last_peer_seq_; }
  /// How many times poll() saw the link go from no peer to a peer (a new host connected;
  /// 1 after the first poll on an always-connected UART). The core compares it with the
  /// value it last saw to notice a new session that must send Hello again.
  uint32_t connections() const { return connections_; }

  /// Bytes read from the link per ByteLink::read call.
  static constexpr size_t kRxChunk = 512;
  /// ByteLink::read calls per poll() at most, so one poll() handles at most
  /// kRxChunk * kMaxReadsPerPoll bytes (2 KiB: 2 MB/s at a 1 kHz tick).
  static constexpr int kMaxReadsPerPoll = 4;

 private:
  bool decodeFrame(apprentice_link_Envelope& out);
  void noteConnection(bool now_connected);

  hal::ByteLink& link_;
  wire::FrameDecoder decoder_;
  uint8_t rx_[kRxChunk];
  size_t rx_len_ = 0, rx_pos_ = 0;
  uint8_t tx_payload_[wire::kMaxEnvelopeSize];
  uint8_t tx_frame_[wire::kMaxFrameSize];
  uint32_t seq_ = 0;
  uint32_t last_peer_seq_ = 0;
  uint32_t connections_ = 0;
  bool was_connected_ = false;
  apprentice_link_LinkCounters counters_ = apprentice_link_LinkCounters_init_zero;
};

}  // namespace apprentice::fw

// The firmware's end of the link: turns bytes from a hal::ByteLink into nanopb Envelopes and
// back, numbering what it sends and counting everything it had to drop (LinkCounters, shown
// in Status). With a pre-shared key it speaks the authenticated link of wire/link_auth.h:
// every envelope in and out carries a tag, and envelopes replayed or out of order within a
// session are refused. No heap: every buffer is a fixed-size member.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "wire/frame.h"
#include "wire/link_auth.h"
#include "hal/byte_link.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

class LinkEndpoint {
 public:
  /// The link must outlive the endpoint.
  explicit LinkEndpoint(hal::ByteLink& link);
  LinkEndpoint(const LinkEndpoint&) = delete;
  LinkEndpoint& operator=(const LinkEndpoint&) = delete;

  /// Requires authentication with the pre-shared key psk[0, n) (wire::kLinkKeyMinSize to
  /// kLinkKeyMaxSize bytes); false, and every frame refused, for a key of another length.
  bool setKey(const uint8_t* psk, size_t n);
  /// True when a key was set (valid or not): plain frames are refused.
  bool requiresAuthentication() const { return keyed_; }

  /// Reads what the link has and returns true with the next valid Envelope in out; call it
  /// until it returns false. Garbage, bad frames and undecodable or bodiless envelopes are
  /// dropped and counted; so are frames refused by the authentication, which also leave a
  /// refusal() for the session to answer. Bounded work per call: at most kMaxReadsPerPoll
  /// reads of kRxChunk bytes, so false means "nothing more now" (the link is empty or this
  /// call's budget is spent; the rest is handled by the next call). When the link gets a new
  /// peer (connected() goes false then true, checked around every read) a partial frame,
  /// the old peer's seq and its session are forgotten.
  bool poll(apprentice_link_Envelope& out);

  /// Sets env.seq to the next number of this endpoint's own counter (1, 2, ...; every call
  /// uses one, so a gap in seq at the peer means a frame was lost) and env.ack to
  /// lastPeerSeq(), encodes it, seals it under the session key on an authenticated link, and
  /// writes the whole frame, or nothing: if writable() is smaller than the frame, or the
  /// envelope does not encode (a count over its bound), tx_dropped is counted and false
  /// returned. Returns false without counting while the link has no peer (connected() is
  /// false), or on an authenticated link that has no session yet.
  bool send(apprentice_link_Envelope& env);
  /// As send(), but always a plain frame: for refusing a peer that cannot read the session.
  bool sendPlain(apprentice_link_Envelope& env);

  /// Whether the last envelope poll() returned came under the hello key (a Hello from a
  /// host that has no session yet) rather than the session key or a plain frame.
  bool lastWasHelloKey() const { return last_hello_key_; }
  /// Starts a session from the host's and the firmware's nonces: from now on envelopes in
  /// and out go under the session key, and the replay window starts afresh.
  void startSession(const uint8_t host_nonce[wire::kNonceSize], const uint8_t fw_nonce[wire::kNonceSize]);
  void endSession() { keys_.endSession(); }
  bool hasSession() const { return keys_.hasSession(); }

  /// Why the last refused frame was refused (a reason for a plain Hello refusal), or
  /// nullptr; cleared by the call.
  const char* takeRefusal() {
    const char* r = refusal_;
    refusal_ = nullptr;
    return r;
  }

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
  bool decodeEnvelope(const uint8_t* p, size_t n, apprentice_link_Envelope& out);
  void refuse(uint32_t& counter, const char* why);
  bool sendFrame(apprentice_link_Envelope& env, bool plain);
  void noteConnection(bool now_connected);

  hal::ByteLink& link_;
  wire::FrameDecoderN<wire::kMaxLinkPayload> decoder_;
  wire::LinkKeys keys_;
  wire::ReplayWindow window_;
  bool keyed_ = false;
  bool last_hello_key_ = false;
  const char* refusal_ = nullptr;
  uint8_t rx_[kRxChunk];
  size_t rx_len_ = 0, rx_pos_ = 0;
  uint8_t tx_payload_[wire::kMaxLinkPayload];
  uint8_t tx_frame_[wire::kMaxAuthFrameSize];
  uint32_t seq_ = 0;
  uint32_t last_peer_seq_ = 0;
  uint32_t connections_ = 0;
  bool was_connected_ = false;
  apprentice_link_LinkCounters counters_ = apprentice_link_LinkCounters_init_zero;
};

}  // namespace apprentice::fw

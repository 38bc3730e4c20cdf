// The firmware's session with its host over the link: the Hello handshake (protocol version
// and schema hash must match; on an authenticated link also the nonces that key the session),
// a new peer having to say Hello again, the time of the last message for the watchdog, and
// the messages the firmware sends (acks, faults, telemetry, refusals).
#pragma once
#include <stdint.h>

#include "firmware/link/endpoint.h"
#include "hal/byte_link.h"
#include "hal/clock.h"
#include "hal/random.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

/// Build-time identity of this firmware; tests may change the schema hash to act as a
/// firmware built from another schema.
struct FirmwareConfig {
  uint32_t protocol_version;
  uint32_t schema_hash;
  uint32_t fixture_schema_hash;
  /// The link's pre-shared key (docs/link.md "Authenticated link"); link_key_size 0 serves
  /// an unauthenticated link.
  uint8_t link_key[wire::kLinkKeyMaxSize] = {};
  uint8_t link_key_size = 0;
};
FirmwareConfig defaultFirmwareConfig();

class LinkSession {
 public:
  /// board: the name Hello reports; devices: bit (1 << apprentice_link_Device) per device;
  /// random: the source of the firmware's nonces (an authenticated link needs one).
  LinkSession(hal::ByteLink& link, const hal::Clock& clock, const FirmwareConfig& config, const char* board,
              uint32_t devices, hal::Random* random = nullptr);

  /// Starts the watchdog's count of silence from now (at power-up).
  void start() { last_rx_us_ = clock_.micros(); }
  /// The next valid envelope from the link, if one arrived (bounded work, see LinkEndpoint).
  /// A frame the authentication refused is answered with a plain Hello refusal naming why,
  /// at most once per kRefusalPeriod_us.
  bool receive(apprentice_link_Envelope& out);
  /// True once for each new peer since the last call: it must say Hello before it is served.
  bool newPeer();
  /// Answers a Hello with the firmware's own; true when the peer was accepted. On an
  /// authenticated link the Hello must have come under the hello key with a 16-byte nonce:
  /// a new nonce starts a session with a fresh firmware nonce, the current one is answered
  /// again with the same (a host repeating its Hello).
  bool answerHello(const apprentice_link_Hello& h);
  bool handshaken() const { return handshaken_; }
  /// Firmware time since the last valid envelope arrived (us).
  uint64_t silence_us() const { return clock_.micros() - last_rx_us_; }

  /// Acks the command seq (its first try's seq) and remembers the answer, so a retry of it is
  /// answered again without running it twice.
  void ack(uint32_t seq, apprentice_link_Result result, const char* detail);
  /// If the command seq (a first try's seq) was answered in this session, sends that answer
  /// again and returns true.
  bool ackAgain(uint32_t seq);
  /// Answers remembered for retries, newest first over the last kCommandLog commands.
  static constexpr int kCommandLog = 8;
  /// Reports a fault to a handshaken peer.
  void sendFault(apprentice_link_FaultCode code, int joint, double value, const char* detail);
  /// The outgoing envelope, cleared, with body `tag` to fill in; then send() it.
  apprentice_link_Envelope& message(pb_size_t tag);
  void send() { endpoint_.send(tx_); }

  const apprentice_link_LinkCounters& counters() const { return endpoint_.counters(); }
  bool authenticated() const { return endpoint_.requiresAuthentication(); }
  /// Shortest firmware time between two refusals sent for refused frames.
  static constexpr uint64_t kRefusalPeriod_us = 250000;
  void countNotHandshaken() { endpoint_.countNotHandshaken(); }
  void countUnknownBody() { endpoint_.countUnknownBody(); }

 private:
  LinkEndpoint endpoint_;
  const hal::Clock& clock_;
  FirmwareConfig config_;
  const char* board_;
  uint32_t devices_;
  hal::Random* random_;
  bool handshaken_ = false;
  uint32_t connections_seen_ = 0;
  uint64_t last_rx_us_ = 0;
  bool refused_before_ = false;
  uint64_t last_refusal_us_ = 0;
  struct Answer {
    uint32_t seq;
    apprentice_link_Result result;
    char detail[sizeof(apprentice_link_CommandAck{}.detail)];
  };
  Answer answers_[kCommandLog] = {};
  int next_answer_ = 0;
  uint8_t host_nonce_[wire::kNonceSize] = {};
  uint8_t fw_nonce_[wire::kNonceSize] = {};
  void refuse(const char* why);
  bool answerAuthenticated(apprentice_link_Hello& r, const apprentice_link_Hello& h);
  apprentice_link_Envelope tx_{};
};

/// Copies src into dst[0, cap) with a terminating NUL, cut to fit.
void copyText(char* dst, size_t cap, const char* src);

}  // namespace apprentice::fw

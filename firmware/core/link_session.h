// The firmware's session with its host over the link: the Hello handshake (protocol version
// and schema hash must match), a new peer having to say Hello again, the time of the last
// message for the watchdog, and the messages the firmware sends (acks, faults, telemetry).
#pragma once
#include <stdint.h>

#include "firmware/link/endpoint.h"
#include "hal/byte_link.h"
#include "hal/clock.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

/// Build-time identity of this firmware; tests may change the schema hash to act as a
/// firmware built from another schema.
struct FirmwareConfig {
  uint32_t protocol_version;
  uint32_t schema_hash;
  uint32_t fixture_schema_hash;
};
FirmwareConfig defaultFirmwareConfig();

class LinkSession {
 public:
  /// board: the name Hello reports; devices: bit (1 << apprentice_link_Device) per device.
  LinkSession(hal::ByteLink& link, const hal::Clock& clock, const FirmwareConfig& config, const char* board,
              uint32_t devices);

  /// Starts the watchdog's count of silence from now (at power-up).
  void start() { last_rx_us_ = clock_.micros(); }
  /// The next valid envelope from the link, if one arrived (bounded work, see LinkEndpoint).
  bool receive(apprentice_link_Envelope& out);
  /// True once for each new peer since the last call: it must say Hello before it is served.
  bool newPeer();
  /// Answers a Hello with the firmware's own; true when the peer was accepted.
  bool answerHello(const apprentice_link_Hello& h);
  bool handshaken() const { return handshaken_; }
  /// Firmware time since the last valid envelope arrived (us).
  uint64_t silence_us() const { return clock_.micros() - last_rx_us_; }

  void ack(uint32_t seq, apprentice_link_Result result, const char* detail);
  /// Reports a fault to a handshaken peer.
  void sendFault(apprentice_link_FaultCode code, int joint, double value, const char* detail);
  /// The outgoing envelope, cleared, with body `tag` to fill in; then send() it.
  apprentice_link_Envelope& message(pb_size_t tag);
  void send() { endpoint_.send(tx_); }

  const apprentice_link_LinkCounters& counters() const { return endpoint_.counters(); }
  void countNotHandshaken() { endpoint_.countNotHandshaken(); }
  void countUnknownBody() { endpoint_.countUnknownBody(); }

 private:
  LinkEndpoint endpoint_;
  const hal::Clock& clock_;
  FirmwareConfig config_;
  const char* board_;
  uint32_t devices_;
  bool handshaken_ = false;
  uint32_t connections_seen_ = 0;
  uint64_t last_rx_us_ = 0;
  apprentice_link_Envelope tx_{};
};

/// Copies src into dst[0, cap) with a terminating NUL, cut to fit.
void copyText(char* dst, size_t cap, const char* src);

}  // namespace apprentice::fw

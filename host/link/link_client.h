// The host's client of the firmware link: connects by URL, performs the Hello handshake,
// sends commands and waits for their CommandAck, keeps the latest Telemetry, Status,
// GloveSample and Fault, records or streams telemetry, and sends a Heartbeat every 20 ms so
// the firmware's link watchdog (250 ms of silence while moving) stays quiet.
//
// Threads: a reader thread decodes everything the firmware sends; a heartbeat thread runs
// after a successful hello(). Every public method is thread-safe. Callbacks run on the
// reader thread and must not call back into the client's blocking methods.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "host/link/transport.h"
#include "wire/link_auth.h"
#include "proto/link.pb.h"
#include "proto/schema_hash.h"

namespace apprentice::link {

struct LinkClientOptions {
  /// Wall time allowed for the TCP connection, seconds.
  double connect_timeout_s = 5.0;
  /// Wall time hello() waits for the firmware's Hello, seconds.
  double hello_timeout_s = 3.0;
  /// Wall-time period of the Heartbeat thread, seconds; 0 disables it.
  double heartbeat_period_s = 0.020;
  /// What this host claims in its Hello. Tests change them to provoke a refusal.
  uint32_t protocol_version = proto::kProtocolVersion;
  uint32_t schema_hash = proto::kSchemaHash;
  std::string board = "host";
  /// The link's pre-shared key (common/link_key.h reads a key file); empty speaks the plain
  /// link. With a key every frame is authenticated (docs/link.md "Authenticated link").
  std::vector<uint8_t> link_key;
  /// Wall time command() and status() wait for an answer before they send the request again
  /// (a command as a retry of its first try, which the firmware answers without running it
  /// twice), seconds; 0 sends once.
  double retry_s = 0.25;
  /// How many recent Telemetry messages waitTelemetry() can look back over.
  size_t telemetry_history = 4096;
};

/// Client options with the pre-shared key of the key file at key_path (common/link_key.h),
/// or the defaults when key_path is empty. Throws apprentice::Error for a bad key file.
LinkClientOptions linkOptionsWithKey(const std::string& key_path);

/// What the host received and dropped on the link, by reason.
struct HostLinkCounters {
  uint64_t frames_ok = 0;     ///< envelopes decoded
  uint64_t bad_cobs = 0;
  uint64_t bad_crc = 0;
  uint64_t oversize = 0;
  uint64_t truncated = 0;
  uint64_t decode_error = 0;  ///< good CRC but not an Envelope
  uint64_t unknown_body = 0;  ///< Envelope with no body this host knows
  uint64_t seq_gaps = 0;      ///< firmware envelopes missing from its seq sequence (lost)
  uint64_t tx_frames = 0;     ///< frames this host sent
  uint64_t telemetry = 0;     ///< Telemetry messages received
  uint64_t retries = 0;       ///< commands and status requests sent again for want of an answer
  uint64_t auth_failed = 0;      ///< frames whose tag did not match (another key, altered bytes)
  uint64_t auth_missing = 0;     ///< plain frames on an authenticated link (refusals excepted)
  uint64_t auth_unexpected = 0;  ///< authenticated frames, but this host has no key
  uint64_t replayed = 0;         ///< envelopes whose seq was already accepted in this session
  uint64_t reordered = 0;        ///< envelopes older than the newest accepted one
};

class LinkClient {
 public:
  explicit LinkClient(LinkClientOptions options = {});
  /// Stops the threads and closes the link.
  ~LinkClient();
  LinkClient(const LinkClient&) = delete;
  LinkClient& operator=(const LinkClient&) = delete;

  /// Opens the link named by url (see parseLinkUrl) and starts the reader thread. Throws
  /// apprentice::Error for a bad URL or when it cannot connect. Once per client.
  void connect(const std::string& url);
  /// Sends Hello{protocol_version, schema_hash, board} (again every 0.5 s until answered)
  /// and waits for the firmware's Hello. Throws apprentice::Error, naming both sides'
  /// versions and schema hashes, when they differ; naming the firmware's reason when it
  /// refused (a wrong key, a key on one side only); and on timeout. On success starts the
  /// heartbeat and returns the firmware's Hello (its board name). With a link key the Hello
  /// carries a fresh nonce and the firmware's answer starts the session.
  Hello hello();
  /// connect(url) then hello().
  Hello open(const std::string& url);
  /// Stops the threads and closes the link (idempotent).
  void close();

  /// True while the link is open and the reader has not seen it fail.
  bool connected() const;
  /// True after a successful hello().
  bool handshaken() const;
  /// The URL connected to, canonical form.
  std::string url() const;

  /// Sends env (any body) with the next seq and ack; returns the seq used. Throws
  /// apprentice::Error if the link is closed.
  uint32_t send(Envelope env);
  /// Sends a command (env with its body set) and waits up to timeout_s for the CommandAck
  /// whose command_seq is this envelope's seq, sending it again as a retry (retry_of) every
  /// retry_s without one. Throws apprentice::Error on timeout or when the link fails; the
  /// ack's result (OK or not) is returned, not thrown.
  CommandAck command(const Envelope& env, double timeout_s = 2.0);
  /// Sends StatusRequest and returns the first Status the firmware sends after it has
  /// seen the request (Envelope.ack >= the request's seq). Throws on timeout.
  Status status(double timeout_s = 2.0);

  std::optional<Telemetry> latestTelemetry() const;
  std::optional<Status> latestStatus() const;
  std::optional<GloveSample> latestGlove() const;
  std::optional<Fault> latestFault() const;
  /// Every Fault received since connect, oldest first.
  std::vector<Fault> faults() const;

  /// Waits up to timeout_s (wall time) for a Telemetry message received after this call
  /// started, or among the last telemetry_history ones if include_recent, for which pred is
  /// true, and returns it. Throws apprentice::Error on timeout (saying what it waited for,
  /// from what) or when the link fails.
  Telemetry waitTelemetry(const std::function<bool(const Telemetry&)>& pred, double timeout_s,
                          const std::string& what = "telemetry condition",
                          bool include_recent = false);

  /// Calls fn on the reader thread for every envelope the firmware sends (telemetry,
  /// glove, faults, acks, ...); returns an id for unsubscribe().
  int subscribe(std::function<void(const Envelope&)> fn);
  void unsubscribe(int id);
  /// Starts keeping every Telemetry message (clears an earlier recording).
  void startRecording();
  /// Stops recording and returns what was kept, in arrival order.
  std::vector<Telemetry> stopRecording();

  /// Snapshot of the host-side counters.
  HostLinkCounters counters() const;

 private:
  void readerLoop();
  void heartbeatLoop();
  void handle(const Envelope& env);
  /// The envelope of a received frame's payload, authenticated as the link requires; false
  /// (counted) when the frame is refused.
  bool openFrame(const uint8_t* p, size_t n, Envelope& env);
  /// payload (env serialized) as an authenticated payload: under the session key, or the
  /// hello key for a Hello before the session.
  std::string seal(const Envelope& env, const std::string& payload);
  void fail(const std::string& why);
  void throwIfFailed(std::unique_lock<std::mutex>& lock) const;
  uint32_t sendLocked(Envelope& env);

  LinkClientOptions opt_;
  std::unique_ptr<Transport> transport_;
  std::string url_;
  std::thread reader_, heartbeat_;

  mutable std::mutex tx_mu_;  // serializes writes; guards tx_seq_
  uint32_t tx_seq_ = 0;

  std::mutex auth_mu_;  // the keys, nonce and window (reader and senders use them)
  wire::LinkKeys keys_;
  wire::ReplayWindow rx_window_;
  uint8_t host_nonce_[wire::kNonceSize] = {};
  bool nonce_drawn_ = false;

  mutable std::mutex mu_;  // everything below
  std::condition_variable cv_;
  bool stopping_ = false;
  bool failed_ = false;
  std::string error_;
  bool handshaken_ = false;
  std::optional<Hello> peer_hello_;
  uint32_t peer_seq_ = 0;       // highest seq received (sent back as ack)
  bool peer_seq_valid_ = false;
  std::map<uint32_t, std::optional<CommandAck>> pending_acks_;
  std::optional<Telemetry> telemetry_;
  std::optional<Status> status_;
  uint32_t status_ack_ = 0;     // Envelope.ack of the latest Status
  uint64_t status_count_ = 0;
  std::optional<GloveSample> glove_;
  std::vector<Fault> faults_;
  std::deque<Telemetry> history_;
  uint64_t history_end_ = 0;    // index one past the newest in history_
  bool recording_ = false;
  std::vector<Telemetry> recording_buf_;
  HostLinkCounters counters_;

  std::mutex sub_mu_;  // held while callbacks run, so unsubscribe() waits for them
  std::map<int, std::function<void(const Envelope&)>> subscribers_;
  int next_subscriber_ = 1;
};

/// The name of an envelope's body, e.g. "joint_move" ("none" when unset), for messages.
std::string bodyName(const Envelope& env);

/// A subscription that ends with its scope: unsubscribes `id` from `link` on destruction.
class ScopedSubscription {
 public:
  ScopedSubscription(LinkClient& link, int id) : link_(link), id_(id) {}
  ~ScopedSubscription() { link_.unsubscribe(id_); }
  ScopedSubscription(const ScopedSubscription&) = delete;
  ScopedSubscription& operator=(const ScopedSubscription&) = delete;

 private:
  LinkClient& link_;
  int id_;
};

}  // namespace apprentice::link

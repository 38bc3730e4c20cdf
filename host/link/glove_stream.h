// The firmware's glove samples on the host: turns the firmware's glove stream on, hands every
// sample (30 Hz, link.proto GloveSample) to a callback or keeps it in a queue, and turns the
// stream off again when it goes. One for every command that reads the glove.
#pragma once
#include <functional>
#include <mutex>
#include <vector>

#include "host/link/link_client.h"

namespace apprentice::link {

class GloveStream {
 public:
  /// Called on the link's reader thread for every sample; must not block on the client.
  using Callback = std::function<void(const GloveSample&)>;

  /// Subscribes to the client's envelopes, then asks the firmware for its glove stream with
  /// telemetry at telemetry_hz (a divisor of 1000; TelemetryConfig sets both at once). With a
  /// callback every sample goes to it; without one they are queued for take(). Throws
  /// apprentice::Error, naming the firmware's reason, when the firmware refuses.
  GloveStream(LinkClient& client, unsigned telemetry_hz, Callback on_sample = {});
  /// Unsubscribes and asks the firmware to stop the glove stream (telemetry stays at the
  /// rate given), without waiting for its answer.
  ~GloveStream();
  GloveStream(const GloveStream&) = delete;
  GloveStream& operator=(const GloveStream&) = delete;

  /// The queued samples, oldest first, and an empty queue (always empty with a callback).
  std::vector<GloveSample> take();
  /// Samples received so far.
  size_t received() const;

 private:
  LinkClient& client_;
  unsigned telemetry_hz_;
  Callback on_sample_;
  mutable std::mutex mu_;
  std::vector<GloveSample> queue_;
  size_t received_ = 0;
  int subscription_ = -1;
};

}  // namespace apprentice::link

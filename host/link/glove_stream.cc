#include "host/link/glove_stream.h"

#include <string>

#include "common/error.h"

namespace apprentice::link {

namespace {
Envelope telemetryConfig(unsigned telemetry_hz, bool glove) {
  Envelope e;
  e.mutable_telemetry_config()->set_telemetry_hz(telemetry_hz);
  e.mutable_telemetry_config()->set_glove(glove);
  return e;
}
}  // namespace

GloveStream::GloveStream(LinkClient& client, unsigned telemetry_hz, Callback on_sample)
    : client_(client), telemetry_hz_(telemetry_hz), on_sample_(std::move(on_sample)) {
  subscription_ = client_.subscribe([this](const Envelope& e) {
    if (!e.has_glove()) return;
    if (on_sample_) {
      on_sample_(e.glove());
      std::lock_guard<std::mutex> lock(mu_);
      ++received_;
      return;
    }
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_back(e.glove());
    ++received_;
  });
  try {
    const CommandAck ack = client_.command(telemetryConfig(telemetry_hz_, true));
    if (ack.result() != RESULT_OK) throw Error(client_.url() + ": glove stream refused: " + ack.detail());
  } catch (...) {
    client_.unsubscribe(subscription_);
    throw;
  }
}

GloveStream::~GloveStream() {
  client_.unsubscribe(subscription_);
  try {
    if (client_.connected()) client_.send(telemetryConfig(telemetry_hz_, false));
  } catch (const Error&) {
    // The link went down: the firmware stops streaming to a peer that is gone anyway.
  }
}

std::vector<GloveSample> GloveStream::take() {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<GloveSample> out;
  out.swap(queue_);
  return out;
}

size_t GloveStream::received() const {
  std::lock_guard<std::mutex> lock(mu_);
  return received_;
}

}  // namespace apprentice::link

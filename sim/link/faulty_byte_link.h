// Faults on the firmware link, injected in the simulator between the firmware and its real
// link (TCP or pty): bytes lost, bits flipped, bytes duplicated, bursts of loss, every byte
// delayed, and a link that stalls (passes nothing either way) for seconds at a time. Applied
// to both directions, timed in firmware time, reproducible from a seed.
//
//   apprentice-firmware --link tcp://127.0.0.1:0 --link-faults loss=0.01,flip=0.001,seed=3
#pragma once
#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>

#include "hal/clock.h"
#include "sim/link/sim_byte_link.h"

namespace apprentice::sim {

struct LinkFaults {
  double loss = 0.0;          ///< probability that a byte is lost
  double flip = 0.0;          ///< probability that one bit of a byte is flipped
  double duplicate = 0.0;     ///< probability that a byte is sent twice
  double burst = 0.0;         ///< probability that a byte starts a burst of burst_bytes lost bytes
  int burst_bytes = 32;
  double delay_s = 0.0;       ///< every byte arrives this much firmware time late
  double stall_every_s = 0.0; ///< every this much firmware time the link stalls ...
  double stall_s = 0.0;       ///< ... for this long: nothing passes, bytes wait
  uint64_t seed = 1;

  bool any() const {
    return loss > 0 || flip > 0 || duplicate > 0 || burst > 0 || delay_s > 0 || (stall_every_s > 0 && stall_s > 0);
  }
};

/// Parses "key=value,..." with keys loss, flip, dup, burst, burst_bytes, delay_s,
/// stall_every_s, stall_s, seed. Throws apprentice::Error naming the key for an unknown key,
/// a value that is not a number, a probability outside [0, 1], or a negative time.
LinkFaults parseLinkFaults(const std::string& spec);

/// What the faults did, each direction together.
struct LinkFaultCounters {
  uint64_t bytes = 0, lost = 0, flipped = 0, duplicated = 0, bursts = 0, stalls = 0;
};

class FaultyByteLink final : public SimByteLink {
 public:
  /// clock: firmware time (the board's clock), which times delays and stalls; it must
  /// outlive the link. setClock() may set it after construction.
  FaultyByteLink(std::unique_ptr<SimByteLink> inner, const LinkFaults& faults, const hal::Clock* clock = nullptr);
  void setClock(const hal::Clock* clock) { clock_ = clock; }

  size_t read(uint8_t* buf, size_t max) override;
  size_t writable() const override;
  size_t write(const uint8_t* buf, size_t n) override;
  bool connected() const override { return inner_->connected(); }
  std::string url() const override { return inner_->url(); }
  const LinkFaultCounters& counters() const { return counters_; }

 private:
  struct Pending {
    uint64_t due_us;
    uint8_t byte;
  };
  uint64_t now() const { return clock_ ? clock_->micros() : 0; }
  bool stalled() const;
  /// The faults applied to one byte on its way; appends what arrives to q.
  void pass(uint8_t b, std::deque<Pending>& q);
  void flushOut();

  std::unique_ptr<SimByteLink> inner_;
  LinkFaults f_;
  const hal::Clock* clock_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  int burst_left_ = 0;
  bool was_stalled_ = false;
  std::deque<Pending> in_, out_;
  LinkFaultCounters counters_;
  static constexpr size_t kMaxQueued = 64 * 1024;
};

}  // namespace apprentice::sim

// Paces the lockstep loop so that simulated time runs at `speedup` times wall-clock time
// (DESIGN.md "Time"): while (running) { firmware.tick(); world.step(); pacer.wait(world.time_us()); }
#pragma once
#include <chrono>
#include <cstdint>

namespace apprentice::sim {

class Pacer {
 public:
  using Clock = std::chrono::steady_clock;
  /// speedup > 0: sim time runs at speedup x wall time; <= 0 (or not finite): unpaced.
  explicit Pacer(double speedup = 1.0);
  /// Sleeps until the wall time at which sim time `sim_time_us` is due. The first call (and
  /// the first after reset()) only sets the reference. If the loop falls more than
  /// kMaxLag behind (a stalled process), the reference is moved up rather than racing to
  /// catch up.
  void wait(uint64_t sim_time_us);
  /// Wall time at which sim_time_us is due, without sleeping (the reference must be set).
  Clock::time_point deadline(uint64_t sim_time_us) const;
  /// Starts over: the next wait() sets a new reference (after a scene reload, a pause).
  void reset() { started_ = false; }
  bool paced() const { return speedup_ > 0; }
  double speedup() const { return speedup_; }
  /// Lag beyond which the pacer stops trying to catch up.
  static constexpr std::chrono::milliseconds kMaxLag{200};

 private:
  double speedup_;
  bool started_ = false;
  uint64_t sim_start_us_ = 0;
  Clock::time_point wall_start_{};
};

}  // namespace apprentice::sim

// Fixed-rate cooperative scheduler: tasks run every Nth tick of the 1 kHz control tick, in
// registration order. No allocation: the task table is a fixed array.
#pragma once
#include <stdint.h>

#include "hal/clock.h"

namespace apprentice::fw {

class Scheduler {
 public:
  using Fn = void (*)(void* ctx);
  static constexpr int kMaxTasks = 12;
  static constexpr uint32_t kTickRateHz = 1000;
  static constexpr uint32_t kTickPeriodUs = 1000000 / kTickRateHz;

  explicit Scheduler(const hal::Clock& clock) : clock_(clock) {}
  /// Adds a task run every `every_ticks` ticks (>= 1). False when the table is full.
  bool add(const char* name, Fn fn, void* ctx, uint32_t every_ticks);
  /// Changes a task's rate; 0 disables it.
  void setRate(int task, uint32_t every_ticks);
  /// Runs the due tasks of one tick; counts an overrun when they took longer than a period
  /// of the clock (always 0 in lockstep simulation, where time stands still in a tick).
  void tick();
  uint64_t ticks() const { return ticks_; }
  uint32_t overruns() const { return overruns_; }
  int taskCount() const { return count_; }

 private:
  struct Task {
    const char* name;
    Fn fn;
    void* ctx;
    uint32_t every;
  };
  const hal::Clock& clock_;
  Task tasks_[kMaxTasks]{};
  int count_ = 0;
  uint64_t ticks_ = 0;
  uint32_t overruns_ = 0;
};

}  // namespace apprentice::fw

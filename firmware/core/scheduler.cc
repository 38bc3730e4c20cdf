#include "firmware/core/scheduler.h"

namespace apprentice::fw {

bool Scheduler::add(const char* name, Fn fn, void* ctx, uint32_t every_ticks) {
  if (count_ >= kMaxTasks || fn == nullptr) return false;
  tasks_[count_++] = Task{name, fn, ctx, every_ticks};
  return true;
}

void Scheduler::setRate(int task, uint32_t every_ticks) {
  if (task >= 0 && task < count_) tasks_[task].every = every_ticks;
}

void Scheduler::tick() {
  const uint64_t start = clock_.micros();
  for (int i = 0; i < count_; ++i) {
    const Task& t = tasks_[i];
    if (t.every != 0 && ticks_ % t.every == 0) t.fn(t.ctx);
  }
  ++ticks_;
  if (clock_.micros() - start > kTickPeriodUs) ++overruns_;
}

}  // namespace apprentice::fw

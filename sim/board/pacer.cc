#include "sim/board/pacer.h"

#include <cmath>
#include <thread>

namespace apprentice::sim {

Pacer::Pacer(double speedup) : speedup_(std::isfinite(speedup) && speedup > 0 ? speedup : 0.0) {}

Pacer::Clock::time_point Pacer::deadline(uint64_t sim_time_us) const {
  const double sim_s = static_cast<double>(sim_time_us - sim_start_us_) * 1e-6;
  return wall_start_ + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(sim_s / speedup_));
}

void Pacer::wait(uint64_t sim_time_us) {
  if (!paced()) return;
  const Clock::time_point now = Clock::now();
  if (!started_ || sim_time_us < sim_start_us_) {
    started_ = true;
    sim_start_us_ = sim_time_us;
    wall_start_ = now;
    return;
  }
  const Clock::time_point due = deadline(sim_time_us);
  if (now - due > kMaxLag) {  // fell far behind: re-anchor here
    sim_start_us_ = sim_time_us;
    wall_start_ = now;
    return;
  }
  if (due > now) std::this_thread::sleep_until(due);
}

}  // namespace apprentice::sim

// Shared helpers of the link tests.
#pragma once
#include <chrono>
#include <functional>
#include <thread>

namespace apprentice::link::testing {

/// Polls cond until it is true or timeout_s of wall time passed; returns its last value.
/// Generous timeouts only: this waits on a condition, it does not measure time.
inline bool waitFor(const std::function<bool()>& cond, double timeout_s = 10.0) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  while (!cond()) {
    if (std::chrono::steady_clock::now() > deadline) return cond();
    std::this_thread::sleep_for(std::chrono::microseconds(100));  // a poll period, not a wait
  }
  return true;
}

}  // namespace apprentice::link::testing

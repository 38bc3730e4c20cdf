// Parallel-jaw gripper control on a force-controlled actuator: open, close until contact and
// then squeeze with a set force, and position control, each with contact detection.
#pragma once
#include "hal/gripper.h"

namespace apprentice::fw {

class GripperControl {
 public:
  enum class Mode { kIdle, kOpen, kClose, kPosition };
  void configure(const hal::GripperLimits& limits) noexcept;
  void open() noexcept;
  /// Closes at a moderate speed; on contact squeezes with force_n.
  void close(double force_n) noexcept;
  /// Drives the opening to width_m with at most force_n; stops on contact.
  void position(double width_m, double force_n) noexcept;
  /// Keeps the present force but ends any motion (e-stop).
  void hold() noexcept;
  /// Actuator force command (N, positive opens) for this tick.
  double update(const hal::GripperReading& r, double dt_s) noexcept;

  Mode mode() const noexcept { return mode_; }
  bool contact() const noexcept { return contact_; }
  /// True until the command has settled (opened, squeezing, or at the width).
  bool moving() const noexcept { return moving_; }

 private:
  hal::GripperLimits limits_{0.0, 0.085, 100.0};
  Mode mode_ = Mode::kIdle;
  double force_n_ = 0.0, target_m_ = 0.0, hold_n_ = 0.0;
  bool contact_ = false, moving_ = false;
  double stall_s_ = 0.0, settle_s_ = 0.0;
};

}  // namespace apprentice::fw

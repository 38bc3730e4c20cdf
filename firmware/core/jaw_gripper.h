// The parallel-jaw gripper part of the firmware: reads the device, estimates the jaw speed
// from the width (as on a gripper with only a position encoder), serves GripperCommand and
// runs GripperControl's force output every tick.
#pragma once
#include <stdint.h>

#include "firmware/core/command_result.h"
#include "firmware/core/gripper_control.h"
#include "firmware/core/params.h"
#include "hal/gripper.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

class JawGripper {
 public:
  /// Takes the board's gripper (nullptr: the board has none) and its limits.
  void init(hal::Gripper* gripper);
  bool present() const { return gripper_ != nullptr; }
  /// Reads the jaws. False when the read failed.
  bool sense(double dt_s);
  /// Writes this tick's actuator force.
  void update(double dt_s);
  /// A GripperCommand; the caller checked that nothing is latched.
  CommandResult command(uint32_t seq, const apprentice_link_GripperCommand& g, const ParamTable& params);
  void open() { control_.open(); }
  /// Keeps the present force but ends any motion (e-stop).
  void hold() { control_.hold(); }

  /// The last reading, velocity_m_s being the estimate from the width.
  const hal::GripperReading& reading() const { return reading_; }
  const GripperControl& control() const { return control_; }
  /// Envelope seq of the latest accepted gripper command.
  uint32_t seq() const { return seq_; }

 private:
  hal::Gripper* gripper_ = nullptr;
  GripperControl control_;
  hal::GripperReading reading_{};
  double width_prev_m_ = 0.0, speed_m_s_ = 0.0;
  bool width_valid_ = false;
  uint32_t seq_ = 0;
};

}  // namespace apprentice::fw

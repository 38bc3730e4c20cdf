// The 6-DoF arm: joint encoders in, joint torques out.
#pragma once
#include "hal/status.h"

namespace apprentice::hal {

constexpr int kArmJoints = 6;

/// Hardware limits of one joint, as the drive enforces them.
struct JointLimits {
  double position_min_rad;
  double position_max_rad;
  double velocity_max_rad_s;
  double torque_max_nm;
};

/// Encoder reading of all joints at one instant.
struct JointState {
  double position_rad[kArmJoints];
  double velocity_rad_s[kArmJoints];
};

class Arm {
 public:
  virtual ~Arm() = default;
  /// Reads the joint encoders.
  virtual Status read(JointState& out) = 0;
  /// Commands joint torques (N m), applied until the next call. The backend saturates at its
  /// own torque limits; the firmware must not rely on that.
  virtual Status writeTorques(const double torque_nm[kArmJoints]) = 0;
  /// The drive's limits for joint i.
  virtual Status limits(int joint, JointLimits& out) const = 0;
  /// Engages or releases the holding brakes. Optional.
  virtual Status setBrakes(bool engaged) { return Status::kNotSupported; }
};

}  // namespace apprentice::hal

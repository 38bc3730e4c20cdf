#include "firmware/core/arm_io.h"

namespace apprentice::fw {

hal::Status ArmIo::init(hal::Arm* arm) {
  arm_ = arm;
  if (!arm_) return hal::Status::kOk;
  for (int i = 0; i < kJoints; ++i) {
    hal::JointLimits l;
    if (arm_->limits(i, l) != hal::Status::kOk) return hal::Status::kError;
    q_min_[i] = l.position_min_rad;
    q_max_[i] = l.position_max_rad;
    v_max_[i] = l.velocity_max_rad_s;
    a_max_[i] = i < 3 ? 3.0 : 6.0;
    tau_max_[i] = l.torque_max_nm;
  }
  return sense() ? hal::Status::kOk : hal::Status::kError;
}

bool ArmIo::sense() {
  hal::JointState js;
  sensed_ = arm_ && arm_->read(js) == hal::Status::kOk;
  if (!sensed_) return false;
  for (int i = 0; i < kJoints; ++i) {
    q_[i] = js.position_rad[i];
    qd_[i] = js.velocity_rad_s[i];
  }
  Kinematics k;
  forwardKinematics(model_, q_, k);
  tool_ = k.tool;
  return true;
}

hal::Status ArmIo::writeTorques(const Vector6d& tau_nm) {
  if (!arm_) return hal::Status::kNotSupported;
  double tau[kJoints];
  for (int i = 0; i < kJoints; ++i) tau[i] = tau_nm[i];
  return arm_->writeTorques(tau);
}

}  // namespace apprentice::fw

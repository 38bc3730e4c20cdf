#include "sim/robot/sim_arm.h"

#include <cmath>

namespace apprentice::sim {

hal::Status SimArm::read(hal::JointState& out) {
  world_.jointPositions(out.position_rad);
  world_.jointVelocities(out.velocity_rad_s);
  return hal::Status::kOk;
}

hal::Status SimArm::writeTorques(const double torque_nm[hal::kArmJoints]) {
  for (int i = 0; i < hal::kArmJoints; ++i)
    if (!std::isfinite(torque_nm[i])) return hal::Status::kInvalid;
  world_.setJointTorques(torque_nm);
  return hal::Status::kOk;
}

hal::Status SimArm::limits(int joint, hal::JointLimits& out) const {
  if (joint < 0 || joint >= hal::kArmJoints) return hal::Status::kInvalid;
  out.position_min_rad = -ur5::kPositionMax_rad[joint];
  out.position_max_rad = ur5::kPositionMax_rad[joint];
  out.velocity_max_rad_s = ur5::kVelocityMax_rad_s;
  out.torque_max_nm = ur5::kTorqueMax_nm[joint];
  return hal::Status::kOk;
}

hal::Status SimGripper::read(hal::GripperReading& out) {
  out.width_m = world_.gripperWidth_m();
  out.velocity_m_s = world_.gripperVelocity_m_s();
  out.force_n = world_.gripperSqueezeForce_n();
  out.current_a = 0.0;  // the simulated actuator has no current sensor
  return hal::Status::kOk;
}

hal::Status SimGripper::writeForce(double force_n) {
  if (!std::isfinite(force_n)) return hal::Status::kInvalid;
  world_.setGripperForce(force_n);
  return hal::Status::kOk;
}

hal::Status SimGripper::limits(hal::GripperLimits& out) const {
  out.width_min_m = ur5::kWidthMin_m;
  out.width_max_m = ur5::kWidthMax_m;
  out.force_max_n = ur5::kGripForceMax_n;
  return hal::Status::kOk;
}

}  // namespace apprentice::sim

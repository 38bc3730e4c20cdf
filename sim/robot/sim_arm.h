// The arm's and the parallel-jaw gripper's HAL devices on the simulated world: encoders and
// torques, jaw width, speed and squeeze force, read from and written into a SimWorld.
#pragma once
#include "hal/arm.h"
#include "hal/clock.h"
#include "hal/gripper.h"
#include "sim/robot/sim_world.h"

namespace apprentice::sim {

/// Firmware time = simulated time of the world (advanced by SimWorld::step()).
class SimClock final : public hal::Clock {
 public:
  explicit SimClock(const SimWorld& world) : world_(world) {}
  uint64_t micros() const override { return world_.time_us(); }

 private:
  const SimWorld& world_;
};

/// The arm's drives: encoders read from the world, torques written into it.
class SimArm final : public hal::Arm {
 public:
  explicit SimArm(SimWorld& world) : world_(world) {}
  hal::Status read(hal::JointState& out) override;
  /// kInvalid (and nothing applied) if any torque is not finite; saturated otherwise.
  hal::Status writeTorques(const double torque_nm[hal::kArmJoints]) override;
  hal::Status limits(int joint, hal::JointLimits& out) const override;

 private:
  SimWorld& world_;
};

/// The parallel-jaw gripper's actuator and sensors.
class SimGripper final : public hal::Gripper {
 public:
  explicit SimGripper(SimWorld& world) : world_(world) {}
  hal::Status read(hal::GripperReading& out) override;
  /// kInvalid if not finite; saturated at +-100 N otherwise.
  hal::Status writeForce(double force_n) override;
  hal::Status limits(hal::GripperLimits& out) const override;

 private:
  SimWorld& world_;
};

}  // namespace apprentice::sim

// The arm as the firmware sees it: the drives' limits, the sensed joints and tool pose (from
// the encoders and the firmware's own kinematics), and the torque output.
#pragma once
#include <Eigen/Geometry>

#include "firmware/core/arm_model.h"
#include "hal/arm.h"
#include "hal/status.h"

namespace apprentice::fw {

class ArmIo {
 public:
  explicit ArmIo(const ArmModel& model) : model_(model) {}

  /// Takes the board's arm (nullptr: the board has none), reads its limits and senses once.
  /// kError when a limit or the first encoder read fails; kOk without an arm.
  hal::Status init(hal::Arm* arm);
  bool present() const { return arm_ != nullptr; }

  /// Reads the encoders and computes the tool pose. False when the read failed; the last
  /// values are kept and sensed() stays false until a read succeeds.
  bool sense();
  bool sensed() const { return sensed_; }
  /// Commands joint torques (N m) until the next call.
  hal::Status writeTorques(const Vector6d& tau_nm);

  const Vector6d& q() const { return q_; }     ///< joint angles (rad)
  const Vector6d& qd() const { return qd_; }   ///< joint speeds (rad/s)
  const Eigen::Isometry3d& tool() const { return tool_; }  ///< TCP in the base frame
  const Vector6d& qMin() const { return q_min_; }  ///< position limits (rad)
  const Vector6d& qMax() const { return q_max_; }
  const Vector6d& vMax() const { return v_max_; }  ///< speed limits (rad/s)
  const Vector6d& aMax() const { return a_max_; }  ///< acceleration the moves plan with (rad/s^2)
  const Vector6d& tauMax() const { return tau_max_; }  ///< torque limits (N m)

 private:
  const ArmModel& model_;
  hal::Arm* arm_ = nullptr;
  Vector6d q_min_ = Vector6d::Zero(), q_max_ = Vector6d::Zero(), v_max_ = Vector6d::Zero();
  Vector6d a_max_ = Vector6d::Zero(), tau_max_ = Vector6d::Zero();
  Vector6d q_ = Vector6d::Zero(), qd_ = Vector6d::Zero();
  Eigen::Isometry3d tool_ = Eigen::Isometry3d::Identity();
  bool sensed_ = false;
};

}  // namespace apprentice::fw

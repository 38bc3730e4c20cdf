// Motion supervision: the arm's motion state (idle, joint move, Cartesian move, stopping,
// teleoperation, fault, e-stop), the moves' trajectories and the joint reference they give at
// every tick, controlled stops, and the joint servo that turns the reference into torques.
#pragma once
#include <stdint.h>

#include "firmware/core/arm_io.h"
#include "firmware/core/command_result.h"
#include "firmware/core/params.h"
#include "firmware/core/servo.h"
#include "firmware/core/trajectory.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

class MotionSupervisor {
 public:
  /// Joint targets must stay this far inside the position limits (rad).
  static constexpr double kJointLimitMargin_rad = 0.02;

  MotionSupervisor(const ArmModel& model, const ArmIo& arm, const ParamTable& params)
      : model_(model), arm_(arm), params_(params) {}
  /// Sets the servo up for the arm's torque limits and holds where the arm is.
  void init();

  /// Plans a joint move from the reference (the caller checked that motion is accepted).
  CommandResult startJointMove(uint32_t seq, const apprentice_link_JointMove& m, double now_s);
  /// Plans a straight-line tool move, checked for a joint solution along the whole line.
  CommandResult startCartesianMove(uint32_t seq, const apprentice_link_CartesianMove& m, double now_s);
  /// Teleoperation from now on (the teleoperation part gives the reference).
  void startTeleop(uint32_t seq);
  /// Ends teleoperation, if it runs, with result; the arm holds its reference.
  void endTeleop(apprentice_link_Result result);
  /// The Stop command: a move brakes along its path, teleoperation ends.
  void stop(double now_s);
  /// A fault was latched: a move brakes along its path, teleoperation holds where the arm is.
  void onFault(double now_s);
  /// E-stop: holds exactly where the arm is, servo integral cleared.
  void estop();
  /// The Reset command: idle again, holding where the arm is. False while still stopping.
  bool reset();
  /// The arm was moved under the firmware: any motion ends, hold where the arm is now.
  void holdSensed();
  /// The latched faults leave an idle arm in the fault state until Reset.
  void enterFault() { motion_ = apprentice_link_MotionState_MOTION_FAULT; }

  /// Advances a move's reference to now_s. False when IK lost the Cartesian line (the motion
  /// ends; tracking_error_m says by how much), true otherwise.
  bool update(double now_s, double& tracking_error_m);
  /// The reference the teleoperation part computed for this tick.
  void setReference(const Vector6d& q_rad, const Vector6d& qd_rad_s) {
    q_ref_ = q_rad;
    qd_ref_ = qd_rad_s;
  }
  /// The servo's torques for this tick (gravity from the firmware's model), saturated.
  const Vector6d& servo(double dt_s);
  /// Bit i set when joint i's torque was clipped in the last servo().
  unsigned saturated() const { return servo_.saturated(); }

  apprentice_link_MotionState state() const { return motion_; }
  /// A move or teleoperation is running (the link watchdog applies).
  bool moving() const;
  /// Still braking to a stop: a new motion must wait.
  bool stopping() const { return motion_ == apprentice_link_MotionState_MOTION_STOPPING; }
  uint32_t seq() const { return motion_seq_; }
  apprentice_link_Result result() const { return motion_result_; }
  const Vector6d& qRef() const { return q_ref_; }
  const Vector6d& tau() const { return tau_; }

 private:
  void controlledStop(apprentice_link_Result result, double now_s);
  void holdAtSensed();

  const ArmModel& model_;
  const ArmIo& arm_;
  const ParamTable& params_;
  JointServo servo_;
  apprentice_link_MotionState motion_ = apprentice_link_MotionState_MOTION_IDLE;
  apprentice_link_MotionState stopping_from_ = apprentice_link_MotionState_MOTION_IDLE;
  JointTrajectory joint_traj_;
  CartesianTrajectory cart_traj_;
  double motion_t0_s_ = 0.0;
  Vector6d q_ref_ = Vector6d::Zero(), qd_ref_ = Vector6d::Zero(), tau_ = Vector6d::Zero();
  uint32_t motion_seq_ = 0;
  apprentice_link_Result motion_result_ = apprentice_link_Result_RESULT_OK;
  apprentice_link_Result stop_result_ = apprentice_link_Result_RESULT_STOPPED;
};

}  // namespace apprentice::fw

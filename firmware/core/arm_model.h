// The firmware's own fixed-size model of the arm (UR5-like, standard DH): forward kinematics,
// the tool Jacobian and gravity torques. It is the firmware's copy, written from the same
// numbers as the simulator's model; tests/firmware checks the two agree.
#pragma once
#include <Eigen/Geometry>

#include "hal/arm.h"

namespace apprentice::fw {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
constexpr int kJoints = hal::kArmJoints;

/// Standard Denavit-Hartenberg row: A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha).
struct DhRow {
  double a_m;
  double d_m;
  double alpha_rad;
};

/// Mass properties of one link, centre of mass in its DH frame.
struct LinkMass {
  double mass_kg;
  double com_m[3];
};

/// Description (not state) of the arm: geometry, masses, tool offset.
struct ArmModel {
  DhRow dh[kJoints];
  LinkMass link[kJoints];
  double payload_kg;        ///< gripper body carried by link 6
  double payload_com_m[3];  ///< its centre of mass in the link-6 frame
  double tool_offset_m[3];  ///< tool centre point (TCP) in the link-6 frame
  double gravity_m_s2;      ///< magnitude, acting along -z of the base frame

  /// The UR5-like arm of the simulator with its parallel-jaw gripper.
  static ArmModel ur5();
};

/// Results of forward kinematics at one configuration.
struct Kinematics {
  Eigen::Isometry3d frame[kJoints + 1];  ///< frame[0] = base, frame[i] = DH frame of link i
  Eigen::Isometry3d tool;                ///< TCP in the base frame
};

/// Forward kinematics of every link frame and the TCP.
void forwardKinematics(const ArmModel& m, const Vector6d& q_rad, Kinematics& out);

/// Geometric Jacobian of the TCP: rows 0-2 linear velocity (m/s), rows 3-5 angular (rad/s).
void toolJacobian(const Kinematics& k, Matrix6d& J);

/// Joint torques (N m) that hold the arm still against gravity at q.
Vector6d gravityTorques(const ArmModel& m, const Vector6d& q_rad);

/// Pose error between a target and the current tool pose: [dp (m); rotation vector (rad)],
/// both in the base frame.
Vector6d poseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current);

}  // namespace apprentice::fw

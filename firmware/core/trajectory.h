// Time-parametrized motions: a trapezoidal profile s(t) in [0, 1] with velocity and
// acceleration limits, shared by synchronized joint moves and straight-line Cartesian moves,
// and able to brake to a controlled stop along the same path.
#pragma once
#include "firmware/core/arm_model.h"

namespace apprentice::fw {

/// Trapezoidal (or triangular) profile of the path parameter s from 0 to 1.
class TrapezoidProfile {
 public:
  /// Plans with path-parameter limits sdot_max (1/s) and sddot_max (1/s^2), both > 0.
  void plan(double sdot_max, double sddot_max);
  /// s, ds/dt and d2s/dt2 at time t_s since the start (clamped after the end).
  void sample(double t_s, double& s, double& sdot, double& sddot) const;
  /// Switches to braking at sddot_max from the state at t_s; the motion then ends early.
  void brake(double t_s);
  double duration_s() const { return braking_ ? brake_t0_ + brake_sdot0_ / a_ : t_total_; }
  bool braking() const { return braking_; }

 private:
  double v_ = 1.0, a_ = 1.0, t_acc_ = 0.0, t_flat_ = 0.0, t_total_ = 0.0;
  bool braking_ = false;
  double brake_t0_ = 0.0, brake_s0_ = 0.0, brake_sdot0_ = 0.0;
  void sampleNominal(double t, double& s, double& sdot, double& sddot) const;
};

/// Joint move: q(t) = q0 + (q1 - q0) s(t), every joint within its own limits.
class JointTrajectory {
 public:
  /// Returns false (and plans nothing) if no joint moves.
  bool plan(const Vector6d& q0, const Vector6d& q1, const Vector6d& v_max, const Vector6d& a_max);
  void sample(double t_s, Vector6d& q, Vector6d& qdot) const;
  TrapezoidProfile& profile() { return profile_; }
  const TrapezoidProfile& profile() const { return profile_; }

 private:
  Vector6d q0_ = Vector6d::Zero(), dq_ = Vector6d::Zero();
  TrapezoidProfile profile_;
};

/// Straight-line Cartesian move of the TCP: position along the line, orientation by slerp.
class CartesianTrajectory {
 public:
  /// Linear limits in m/s and m/s^2, angular limits in rad/s and rad/s^2.
  bool plan(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to, double v_m_s,
            double a_m_s2, double w_rad_s, double alpha_rad_s2);
  /// Pose at t_s and the TCP twist [v; w] there.
  void sample(double t_s, Eigen::Isometry3d& pose, Vector6d& twist) const;
  TrapezoidProfile& profile() { return profile_; }
  const TrapezoidProfile& profile() const { return profile_; }
  const Eigen::Isometry3d& target() const { return to_; }

 private:
  Eigen::Isometry3d from_ = Eigen::Isometry3d::Identity(), to_ = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond q_from_ = Eigen::Quaterniond::Identity(), q_to_ = Eigen::Quaterniond::Identity();
  double length_m_ = 0.0, angle_rad_ = 0.0;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  TrapezoidProfile profile_;
};

}  // namespace apprentice::fw

#include "firmware/core/trajectory.h"

#include <math.h>

namespace apprentice::fw {

void TrapezoidProfile::plan(double sdot_max, double sddot_max) {
  v_ = sdot_max;
  a_ = sddot_max;
  braking_ = false;
  // Accelerate to v, cruise, decelerate; triangular when 1 is too short to reach v.
  if (v_ * v_ / a_ >= 1.0) {
    v_ = sqrt(a_);
    t_acc_ = v_ / a_;
    t_flat_ = 0.0;
  } else {
    t_acc_ = v_ / a_;
    t_flat_ = (1.0 - v_ * t_acc_) / v_;
  }
  t_total_ = 2.0 * t_acc_ + t_flat_;
}

void TrapezoidProfile::sampleNominal(double t, double& s, double& sdot, double& sddot) const {
  if (t <= 0.0) {
    s = sdot = sddot = 0.0;
  } else if (t < t_acc_) {
    s = 0.5 * a_ * t * t;
    sdot = a_ * t;
    sddot = a_;
  } else if (t < t_acc_ + t_flat_) {
    s = 0.5 * a_ * t_acc_ * t_acc_ + v_ * (t - t_acc_);
    sdot = v_;
    sddot = 0.0;
  } else if (t < t_total_) {
    const double r = t_total_ - t;
    s = 1.0 - 0.5 * a_ * r * r;
    sdot = a_ * r;
    sddot = -a_;
  } else {
    s = 1.0;
    sdot = sddot = 0.0;
  }
}

void TrapezoidProfile::sample(double t, double& s, double& sdot, double& sddot) const {
  if (!braking_ || t <= brake_t0_) {
    sampleNominal(t, s, sdot, sddot);
    return;
  }
  const double dt = t - brake_t0_;
  const double t_stop = brake_sdot0_ / a_;
  if (dt >= t_stop) {
    s = brake_s0_ + 0.5 * brake_sdot0_ * t_stop;
    sdot = sddot = 0.0;
  } else {
    s = brake_s0_ + brake_sdot0_ * dt - 0.5 * a_ * dt * dt;
    sdot = brake_sdot0_ - a_ * dt;
    sddot = -a_;
  }
  if (s > 1.0) s = 1.0;
}

void TrapezoidProfile::brake(double t) {
  if (braking_) return;
  double s, sdot, sddot;
  sampleNominal(t, s, sdot, sddot);
  braking_ = true;
  brake_t0_ = t;
  brake_s0_ = s;
  brake_sdot0_ = sdot;
}

bool JointTrajectory::plan(const Vector6d& q0, const Vector6d& q1, const Vector6d& v_max,
                           const Vector6d& a_max) {
  q0_ = q0;
  dq_ = q1 - q0;
  // The path parameter's limits are the tightest over joints: |dq_i| sdot <= v_i.
  double sv = 1e9, sa = 1e9;
  for (int i = 0; i < kJoints; ++i) {
    const double d = fabs(dq_[i]);
    if (d < 1e-9) continue;
    sv = fmin(sv, v_max[i] / d);
    sa = fmin(sa, a_max[i] / d);
  }
  if (sv >= 1e9) return false;
  profile_.plan(sv, sa);
  return true;
}

void JointTrajectory::sample(double t, Vector6d& q, Vector6d& qdot) const {
  double s, sdot, sddot;
  profile_.sample(t, s, sdot, sddot);
  q = q0_ + dq_ * s;
  qdot = dq_ * sdot;
}

bool CartesianTrajectory::plan(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                               double v, double a, double w, double alpha) {
  from_ = from;
  to_ = to;
  q_from_ = Eigen::Quaterniond(from.linear());
  q_to_ = Eigen::Quaterniond(to.linear());
  if (q_from_.dot(q_to_) < 0.0) q_to_.coeffs() = -q_to_.coeffs();
  length_m_ = (to.translation() - from.translation()).norm();
  const Eigen::AngleAxisd rel(q_to_ * q_from_.conjugate());
  angle_rad_ = fabs(rel.angle());
  axis_ = rel.axis();
  double sv = 1e9, sa = 1e9;
  if (length_m_ > 1e-7) {
    sv = fmin(sv, v / length_m_);
    sa = fmin(sa, a / length_m_);
  }
  if (angle_rad_ > 1e-6) {
    sv = fmin(sv, w / angle_rad_);
    sa = fmin(sa, alpha / angle_rad_);
  }
  if (sv >= 1e9) return false;
  profile_.plan(sv, sa);
  return true;
}

void CartesianTrajectory::sample(double t, Eigen::Isometry3d& pose, Vector6d& twist) const {
  double s, sdot, sddot;
  profile_.sample(t, s, sdot, sddot);
  const Eigen::Vector3d dp = to_.translation() - from_.translation();
  pose.linear() = q_from_.slerp(s, q_to_).toRotationMatrix();
  pose.translation() = from_.translation() + dp * s;
  twist.head<3>() = dp * sdot;
  twist.tail<3>() = axis_ * (angle_rad_ * sdot);
}

}  // namespace apprentice::fw

// Joint servo: PD with gravity compensation from the firmware's own model and a bounded
// integral term, saturated at the drive's torque limits (ros2_control style: configure
// allocates nothing, update is noexcept).
#pragma once
#include "firmware/core/arm_model.h"

namespace apprentice::fw {

struct ServoGains {
  Vector6d kp_nm_rad;          ///< position gain
  Vector6d kd_nm_s_rad;        ///< velocity gain
  Vector6d ki_nm_rad_s;        ///< integral gain
  Vector6d integral_max_nm;    ///< bound of the integral torque
  /// Gains tuned for the UR5-like arm at 1 kHz.
  static ServoGains ur5();
};

class JointServo {
 public:
  void configure(const ServoGains& gains, const Vector6d& torque_max_nm) noexcept;
  /// Forgets the integral (after a stop, e-stop or large reference jump).
  void reset() noexcept { integral_.setZero(); }
  /// tau = g(q) + Kp (q_ref - q) + Kd (qd_ref - qd) + Ki integral(q_ref - q), saturated.
  /// kp_scale/kd_scale multiply the gains (parameters). Sets saturated() per joint.
  Vector6d update(const Vector6d& q, const Vector6d& qd, const Vector6d& q_ref,
                  const Vector6d& qd_ref, const Vector6d& tau_gravity, double dt_s,
                  double kp_scale = 1.0, double kd_scale = 1.0) noexcept;
  /// Bit i set when joint i's torque was clipped in the last update.
  unsigned saturated() const noexcept { return saturated_; }

 private:
  ServoGains gains_{};
  Vector6d tau_max_ = Vector6d::Constant(1.0);
  Vector6d integral_ = Vector6d::Zero();
  unsigned saturated_ = 0;
};

}  // namespace apprentice::fw

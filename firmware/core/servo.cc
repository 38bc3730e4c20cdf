#include "firmware/core/servo.h"

namespace apprentice::fw {

ServoGains ServoGains::ur5() {
  ServoGains g;
  g.kp_nm_rad << 1200, 1200, 800, 150, 150, 80;
  g.kd_nm_s_rad << 80, 80, 50, 8, 8, 4;
  g.ki_nm_rad_s << 1500, 1500, 1000, 100, 100, 50;
  g.integral_max_nm << 15, 15, 10, 3, 3, 2;
  return g;
}

void JointServo::configure(const ServoGains& gains, const Vector6d& torque_max_nm) noexcept {
  gains_ = gains;
  tau_max_ = torque_max_nm;
  reset();
}

Vector6d JointServo::update(const Vector6d& q, const Vector6d& qd, const Vector6d& q_ref,
                            const Vector6d& qd_ref, const Vector6d& tau_g, double dt,
                            double kp_scale, double kd_scale) noexcept {
  const Vector6d e = q_ref - q;
  integral_ = (integral_ + gains_.ki_nm_rad_s.cwiseProduct(e) * dt)
                  .cwiseMax(-gains_.integral_max_nm)
                  .cwiseMin(gains_.integral_max_nm);
  Vector6d tau = tau_g + kp_scale * gains_.kp_nm_rad.cwiseProduct(e) +
                 kd_scale * gains_.kd_nm_s_rad.cwiseProduct(qd_ref - qd) + integral_;
  saturated_ = 0;
  for (int i = 0; i < kJoints; ++i) {
    if (tau[i] > tau_max_[i]) {
      tau[i] = tau_max_[i];
      saturated_ |= 1u << i;
    } else if (tau[i] < -tau_max_[i]) {
      tau[i] = -tau_max_[i];
      saturated_ |= 1u << i;
    }
  }
  return tau;
}

}  // namespace apprentice::fw

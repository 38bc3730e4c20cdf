#include "firmware/core/ik.h"

namespace apprentice::fw {

IkResult solveIk(const ArmModel& m, const Eigen::Isometry3d& target, const Vector6d& q_min,
                 const Vector6d& q_max, Vector6d& q, const IkOptions& opt) {
  Kinematics k;
  Matrix6d J;
  IkResult r{false, 0, 0.0, 0.0};
  for (int it = 0; it <= opt.max_iterations; ++it) {
    forwardKinematics(m, q, k);
    const Vector6d e = poseError(target, k.tool);
    r.position_error_m = e.head<3>().norm();
    r.orientation_error_rad = e.tail<3>().norm();
    r.iterations = it;
    if (r.position_error_m < opt.position_tol_m && r.orientation_error_rad < opt.orientation_tol_rad) {
      r.converged = true;
      return r;
    }
    if (it == opt.max_iterations) break;
    toolJacobian(k, J);
    const Matrix6d A = J * J.transpose() + opt.damping * opt.damping * Matrix6d::Identity();
    Vector6d dq = J.transpose() * A.ldlt().solve(e);
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (biggest > opt.max_step_rad) dq *= opt.max_step_rad / biggest;
    q = (q + dq).cwiseMax(q_min).cwiseMin(q_max);
  }
  return r;
}

}  // namespace apprentice::fw

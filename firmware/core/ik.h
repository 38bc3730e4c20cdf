// Damped-least-squares inverse kinematics with fixed-size Eigen (no allocation).
#pragma once
#include "firmware/core/arm_model.h"

namespace apprentice::fw {

struct IkOptions {
  double damping = 0.02;            ///< lambda of (J J^T + lambda^2 I)
  double position_tol_m = 1e-5;
  double orientation_tol_rad = 1e-4;
  int max_iterations = 100;
  double max_step_rad = 0.3;        ///< largest joint change per iteration
};

struct IkResult {
  bool converged;
  int iterations;
  double position_error_m;
  double orientation_error_rad;
};

/// Solves for joints that put the TCP at target, starting from q (updated in place) and
/// keeping within [q_min, q_max]: dq = J^T (J J^T + lambda^2 I)^-1 e.
IkResult solveIk(const ArmModel& m, const Eigen::Isometry3d& target, const Vector6d& q_min,
                 const Vector6d& q_max, Vector6d& q, const IkOptions& opt = IkOptions());

}  // namespace apprentice::fw

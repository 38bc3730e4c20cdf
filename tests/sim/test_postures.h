// Test helpers: tool-down postures of the UR5-like arm found with the world's own kinematics.
#pragma once
#include <cmath>

#include "sim/robot/sim_world.h"

namespace apprentice::sim::posture {

// Tool pointing down with q1 = 0: q4 keeps the tool vertical, q5 = -pi/2, q6 = 0.
inline void verticalToolPosture(double q2, double q3, double q1, double q[6]) {
  q[0] = q1;
  q[1] = q2;
  q[2] = q3;
  q[3] = -ur5::kPi / 2 - q2 - q3;
  q[4] = -ur5::kPi / 2;
  q[5] = 0;
}

// Planar inverse kinematics by Newton's method on the world's own FK: TCP at (x, z).
inline void solveXZ(const SimWorld& w, double x, double z, double q[6]) {
  double q2 = ur5::kHome_rad[1], q3 = ur5::kHome_rad[2];
  for (int it = 0; it < 30; ++it) {
    double qq[6];
    verticalToolPosture(q2, q3, 0, qq);
    const RigidPose p = w.toolPoseAt(qq);
    const double ex = x - p.position_m[0], ez = z - p.position_m[2];
    if (std::hypot(ex, ez) < 1e-9) break;
    double J[2][2];
    const double h = 1e-6;
    for (int c = 0; c < 2; ++c) {
      double d2 = c == 0 ? h : 0, d3 = c == 1 ? h : 0;
      verticalToolPosture(q2 + d2, q3 + d3, 0, qq);
      const RigidPose ph = w.toolPoseAt(qq);
      J[0][c] = (ph.position_m[0] - p.position_m[0]) / h;
      J[1][c] = (ph.position_m[2] - p.position_m[2]) / h;
    }
    const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    q2 += (J[1][1] * ex - J[0][1] * ez) / det;
    q3 += (-J[1][0] * ex + J[0][0] * ez) / det;
  }
  verticalToolPosture(q2, q3, 0, q);
}

}  // namespace apprentice::sim::posture

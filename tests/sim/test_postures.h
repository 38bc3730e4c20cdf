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

namespace apprentice::sim::posture {

/// Tool-down posture with the TCP at (x, y, z) by Newton's method on (q1, q2, q3) with the
/// world's own FK (q4 keeps the tool vertical, q5 = -pi/2, q6 = 0). Returns false if it does
/// not converge to 0.01 mm or a joint leaves its limits.
inline bool solveToolDown(const SimWorld& w, double x, double y, double z, double q[6]) {
  double v[3] = {std::atan2(-y, -x) - std::atan2(0.10915, 0.5), ur5::kHome_rad[1],
                 ur5::kHome_rad[2]};
  for (int it = 0; it < 60; ++it) {
    double qq[6];
    verticalToolPosture(v[1], v[2], v[0], qq);
    const RigidPose p = w.toolPoseAt(qq);
    const double e[3] = {x - p.position_m[0], y - p.position_m[1], z - p.position_m[2]};
    if (std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) < 1e-5) {
      for (int i = 0; i < 6; ++i) {
        q[i] = qq[i];
        if (std::abs(q[i]) > ur5::kPositionMax_rad[i]) return false;
      }
      return true;
    }
    double J[3][3];
    const double h = 1e-6;
    for (int c = 0; c < 3; ++c) {
      double d[3] = {0, 0, 0};
      d[c] = h;
      verticalToolPosture(v[1] + d[1], v[2] + d[2], v[0] + d[0], qq);
      const RigidPose ph = w.toolPoseAt(qq);
      for (int r = 0; r < 3; ++r) J[r][c] = (ph.position_m[r] - p.position_m[r]) / h;
    }
    // Solve J dv = e by Cramer's rule; damp big steps.
    const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                       J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                       J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    if (std::abs(det) < 1e-12) return false;
    double dv[3];
    for (int c = 0; c < 3; ++c) {
      double M[3][3];
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) M[r][k] = k == c ? e[r] : J[r][k];
      dv[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
               M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
               M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
    }
    const double n = std::sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
    const double scale = n > 0.3 ? 0.3 / n : 1.0;
    for (int c = 0; c < 3; ++c) v[c] += scale * dv[c];
  }
  return false;
}

}  // namespace apprentice::sim::posture

#include "firmware/core/arm_model.h"

#include <math.h>

namespace apprentice::fw {

ArmModel ArmModel::ur5() {
  // M_PI is not standard C++; newlib leaves it out under -std=c++17.
  const double h = 1.57079632679489661923;
  return ArmModel{
      {{0.0, 0.089159, h}, {-0.425, 0.0, 0.0}, {-0.39225, 0.0, 0.0},
       {0.0, 0.10915, h}, {0.0, 0.09465, -h}, {0.0, 0.0823, 0.0}},
      {{3.7, {0.0, -0.02561, 0.00193}},
       {8.393, {0.2125, 0.0, 0.11336}},
       {2.275, {0.15, 0.0, 0.0265}},
       {1.219, {0.0, -0.0018, 0.01634}},
       {1.219, {0.0, 0.0018, 0.01634}},
       {0.1879, {0.0, 0.0, -0.001159}}},
      // Gripper: palm 0.9 kg at z = 0.06 m plus both jaws 2 x 0.1 kg at z = 0.15 m.
      1.1,
      {0.0, 0.0, (0.9 * 0.06 + 0.2 * 0.15) / 1.1},
      {0.0, 0.0, 0.15},
      9.81};
}

static Eigen::Isometry3d dhTransform(const DhRow& r, double theta) {
  const double ct = cos(theta), st = sin(theta), ca = cos(r.alpha_rad), sa = sin(r.alpha_rad);
  Eigen::Matrix4d A;
  A << ct, -st * ca, st * sa, r.a_m * ct,
       st, ct * ca, -ct * sa, r.a_m * st,
       0, sa, ca, r.d_m,
       0, 0, 0, 1;
  return Eigen::Isometry3d(A);
}

void forwardKinematics(const ArmModel& m, const Vector6d& q, Kinematics& out) {
  out.frame[0] = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kJoints; ++i) out.frame[i + 1] = out.frame[i] * dhTransform(m.dh[i], q[i]);
  out.tool = out.frame[kJoints] *
             Eigen::Translation3d(m.tool_offset_m[0], m.tool_offset_m[1], m.tool_offset_m[2]);
}

void toolJacobian(const Kinematics& k, Matrix6d& J) {
  const Eigen::Vector3d p = k.tool.translation();
  for (int j = 0; j < kJoints; ++j) {
    // Joint j turns about z of frame j (the frame before link j+1).
    const Eigen::Vector3d z = k.frame[j].linear().col(2);
    const Eigen::Vector3d o = k.frame[j].translation();
    J.block<3, 1>(0, j) = z.cross(p - o);
    J.block<3, 1>(3, j) = z;
  }
}

Vector6d gravityTorques(const ArmModel& m, const Vector6d& q) {
  Kinematics k;
  forwardKinematics(m, q, k);
  // tau_j = sum over links i >= j of  m_i g (z_j x (c_i - o_j)) . e_z, where the force that
  // holds link i is +m_i g e_z.
  Eigen::Vector3d com[kJoints + 1];
  double mass[kJoints + 1];
  for (int i = 0; i < kJoints; ++i) {
    com[i] = k.frame[i + 1] * Eigen::Vector3d(m.link[i].com_m[0], m.link[i].com_m[1],
                                              m.link[i].com_m[2]);
    mass[i] = m.link[i].mass_kg;
  }
  com[kJoints] = k.frame[kJoints] *
                 Eigen::Vector3d(m.payload_com_m[0], m.payload_com_m[1], m.payload_com_m[2]);
  mass[kJoints] = m.payload_kg;
  Vector6d tau = Vector6d::Zero();
  for (int j = 0; j < kJoints; ++j) {
    const Eigen::Vector3d z = k.frame[j].linear().col(2);
    const Eigen::Vector3d o = k.frame[j].translation();
    for (int i = j; i <= kJoints; ++i) {
      const Eigen::Vector3d f(0.0, 0.0, mass[i] * m.gravity_m_s2);
      tau[j] += z.dot((com[i] - o).cross(f));
    }
  }
  return tau;
}

Vector6d poseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Vector6d e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

}  // namespace apprentice::fw

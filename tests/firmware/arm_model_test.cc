#include "firmware/core/arm_model.h"

#include <gtest/gtest.h>

#include <random>

#include "firmware/core/ik.h"

namespace apprentice::fw {
namespace {

Vector6d home() {
  Vector6d q;
  q << 0, -1.571, 1.571, -1.571, -1.571, 0;
  return q;
}

Vector6d randomQ(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  Vector6d q;
  for (int i = 0; i < 6; ++i) q[i] = u(rng);
  return q;
}

TEST(ArmModel, HomePostureToolPointsDownInFrontOfTheRobot) {
  Kinematics k;
  forwardKinematics(ArmModel::ur5(), home(), k);
  // Independent hand computation of the UR5 DH chain at home (docs/sim.md).
  EXPECT_NEAR(k.tool.translation().x(), -0.4869, 1e-3);
  EXPECT_NEAR(k.tool.translation().y(), -0.1091, 1e-3);
  EXPECT_NEAR(k.tool.translation().z(), 0.2819, 1e-3);
  EXPECT_NEAR(k.tool.linear().col(2).z(), -1.0, 1e-3);
}

TEST(ArmModel, ZeroPostureIsStretchedAlongMinusX) {
  Kinematics k;
  forwardKinematics(ArmModel::ur5(), Vector6d::Zero(), k);
  // Links 2 and 3 along -x: x = a2 + a3, y = -(d4 + d6 + tool), z = d1 - d5.
  EXPECT_NEAR(k.frame[6].translation().x(), -0.425 - 0.39225, 1e-9);
  EXPECT_NEAR(k.frame[6].translation().y(), -(0.10915 + 0.0823), 1e-9);
  EXPECT_NEAR(k.frame[6].translation().z(), 0.089159 - 0.09465, 1e-9);
}

TEST(ArmModel, JacobianMatchesFiniteDifferences) {
  const ArmModel m = ArmModel::ur5();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector6d q = randomQ(rng);
    Kinematics k;
    forwardKinematics(m, q, k);
    Matrix6d J;
    toolJacobian(k, J);
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Vector6d qp = q;
      qp[j] += h;
      Kinematics kp;
      forwardKinematics(m, qp, kp);
      const Vector6d d = poseError(kp.tool, k.tool) / h;
      for (int r = 0; r < 6; ++r) EXPECT_NEAR(J(r, j), d[r], 1e-4) << "row " << r << " col " << j;
    }
  }
}

double potentialEnergy(const ArmModel& m, const Vector6d& q) {
  Kinematics k;
  forwardKinematics(m, q, k);
  double V = 0;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d c =
        k.frame[i + 1] * Eigen::Vector3d(m.link[i].com_m[0], m.link[i].com_m[1], m.link[i].com_m[2]);
    V += m.link[i].mass_kg * m.gravity_m_s2 * c.z();
  }
  const Eigen::Vector3d p =
      k.frame[6] * Eigen::Vector3d(m.payload_com_m[0], m.payload_com_m[1], m.payload_com_m[2]);
  return V + m.payload_kg * m.gravity_m_s2 * p.z();
}

TEST(ArmModel, GravityTorquesAreTheGradientOfPotentialEnergy) {
  const ArmModel m = ArmModel::ur5();
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector6d q = randomQ(rng);
    const Vector6d tau = gravityTorques(m, q);
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Vector6d qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const double dV = (potentialEnergy(m, qp) - potentialEnergy(m, qm)) / (2 * h);
      EXPECT_NEAR(tau[j], dV, 1e-4) << "joint " << j;
    }
  }
  // The shoulder carries most of the arm when it is stretched out horizontally.
  Vector6d q = Vector6d::Zero();
  EXPECT_GT(fabs(gravityTorques(m, q)[1]), 40.0);
  EXPECT_NEAR(gravityTorques(m, q)[0], 0.0, 1e-9);  // the base axis is vertical
}

TEST(Ik, RecoversRandomReachablePoses) {
  const ArmModel m = ArmModel::ur5();
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.15);
  const Vector6d lo = Vector6d::Constant(-6.28), hi = Vector6d::Constant(6.28);
  int converged = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector6d q_true = randomQ(rng);
    Kinematics k;
    forwardKinematics(m, q_true, k);
    Vector6d q = q_true;
    for (int i = 0; i < 6; ++i) q[i] += n(rng);
    const IkResult r = solveIk(m, k.tool, lo, hi, q);
    if (r.converged) {
      ++converged;
      Kinematics ks;
      forwardKinematics(m, q, ks);
      EXPECT_LT((ks.tool.translation() - k.tool.translation()).norm(), 1e-4);
    }
  }
  EXPECT_GE(converged, 48);  // near singular samples may need more iterations
}

TEST(Ik, RespectsJointLimitsAndReportsFailure) {
  const ArmModel m = ArmModel::ur5();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 2.0, 0.0, 0.5;  // beyond reach (0.95 m)
  Vector6d q = home();
  const IkResult r = solveIk(m, far, Vector6d::Constant(-6.28), Vector6d::Constant(6.28), q);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error_m, 0.5);
  // Limits are never exceeded.
  Vector6d lo = Vector6d::Constant(-0.1), hi = Vector6d::Constant(0.1);
  Vector6d q2 = Vector6d::Zero();
  Kinematics k;
  forwardKinematics(m, home(), k);
  solveIk(m, k.tool, lo, hi, q2);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(q2[i], -0.1);
    EXPECT_LE(q2[i], 0.1);
  }
}

}  // namespace
}  // namespace apprentice::fw

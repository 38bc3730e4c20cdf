#include "firmware/core/trajectory.h"

#include <gtest/gtest.h>

namespace apprentice::fw {
namespace {

TEST(TrapezoidProfile, ReachesOneWithinLimits) {
  TrapezoidProfile p;
  p.plan(0.5, 2.0);  // cruise phase: 0.25 s ramps, T = 0.25 + 2 + 0.25 - ... = 2.25 s
  EXPECT_NEAR(p.duration_s(), 1.0 / 0.5 + 0.5 / 2.0, 1e-12);
  double s, sd, sdd, prev = 0;
  for (double t = 0; t <= p.duration_s() + 0.1; t += 0.001) {
    p.sample(t, s, sd, sdd);
    EXPECT_LE(sd, 0.5 + 1e-12);
    EXPECT_LE(fabs(sdd), 2.0 + 1e-12);
    EXPECT_GE(s, prev - 1e-12);
    prev = s;
  }
  EXPECT_DOUBLE_EQ(s, 1.0);
  EXPECT_DOUBLE_EQ(sd, 0.0);
}

TEST(TrapezoidProfile, TriangularWhenTooShortToCruise) {
  TrapezoidProfile p;
  p.plan(10.0, 4.0);  // v^2/a = 25 > 1: peak speed sqrt(a) = 2
  EXPECT_NEAR(p.duration_s(), 2.0 * sqrt(1.0 / 4.0), 1e-12);
  double s, sd, sdd;
  p.sample(p.duration_s() / 2, s, sd, sdd);
  EXPECT_NEAR(s, 0.5, 1e-9);
  EXPECT_NEAR(sd, 2.0, 1e-9);
}

TEST(TrapezoidProfile, BrakeStopsAtTheDecelerationLimit) {
  TrapezoidProfile p;
  p.plan(0.5, 2.0);
  p.brake(1.0);  // cruising at 0.5: stops after 0.25 s, 0.0625 further on
  double s0, sd0, sdd0, s, sd, sdd;
  p.sample(1.0, s0, sd0, sdd0);
  p.sample(5.0, s, sd, sdd);
  EXPECT_NEAR(s - s0, 0.5 * 0.5 * 0.25, 1e-9);
  EXPECT_EQ(sd, 0.0);
  EXPECT_NEAR(p.duration_s(), 1.25, 1e-12);
}

TEST(JointTrajectory, SynchronizedAndWithinEveryJointsLimits) {
  JointTrajectory jt;
  Vector6d q0 = Vector6d::Zero(), q1;
  q1 << 1.0, -0.5, 0.2, 0.0, 2.0, -1.0;
  const Vector6d v = Vector6d::Constant(1.0), a = Vector6d::Constant(2.0);
  ASSERT_TRUE(jt.plan(q0, q1, v, a));
  Vector6d q, qd, prev_qd = Vector6d::Zero();
  const double T = jt.profile().duration_s();
  for (double t = 0; t <= T; t += 0.001) {
    jt.sample(t, q, qd);
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(fabs(qd[i]), v[i] + 1e-9);
      EXPECT_LE(fabs(qd[i] - prev_qd[i]) / 0.001, a[i] + 1e-6);
      // Every joint is the same fraction of the way at every instant.
      if (i != 3) {
        EXPECT_NEAR((q[i] - q0[i]) / (q1[i] - q0[i]), (q[4] - q0[4]) / (q1[4] - q0[4]), 1e-9);
      }
    }
    prev_qd = qd;
  }
  jt.sample(T, q, qd);
  EXPECT_LT((q - q1).norm(), 1e-12);
  EXPECT_FALSE(jt.plan(q1, q1, v, a));
}

TEST(CartesianTrajectory, StaysOnTheStraightLine) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
  a.translation() << -0.5, -0.1, 0.3;
  b.translation() << -0.3, 0.1, 0.1;
  b.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  CartesianTrajectory ct;
  ASSERT_TRUE(ct.plan(a, b, 0.2, 0.5, 1.0, 2.0));
  const Eigen::Vector3d dir = (b.translation() - a.translation()).normalized();
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  Vector6d tw;
  for (double t = 0; t <= ct.profile().duration_s(); t += 0.01) {
    ct.sample(t, p, tw);
    const Eigen::Vector3d d = p.translation() - a.translation();
    EXPECT_LT((d - dir * d.dot(dir)).norm(), 1e-9);
    EXPECT_LE(tw.head<3>().norm(), 0.2 + 1e-9);
  }
  ct.sample(ct.profile().duration_s(), p, tw);
  EXPECT_LT((p.translation() - b.translation()).norm(), 1e-9);
  EXPECT_LT(Eigen::AngleAxisd(p.linear() * b.linear().transpose()).angle(), 1e-9);
}

}  // namespace
}  // namespace apprentice::fw

// The real firmware core driving the Simbody arm in one process (lockstep, firmware time).
#include <gtest/gtest.h>

#include <random>

#include "tests/hil/sim_harness.h"

namespace apprentice::hil {
namespace {

// The firmware's own arm model and Simbody's were written separately from the same numbers.
TEST(FirmwareOnSim, FirmwareModelAgreesWithSimbody) {
  sim::SimWorld world;
  const fw::ArmModel m = fw::ArmModel::ur5();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  for (int trial = 0; trial < 20; ++trial) {
    double q[6];
    fw::Vector6d qv;
    for (int i = 0; i < 6; ++i) qv[i] = q[i] = u(rng);
    fw::Kinematics k;
    fw::forwardKinematics(m, qv, k);
    const sim::RigidPose tcp = world.toolPoseAt(q);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(k.tool.translation()[i], tcp.position_m[i], 1e-6);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(k.tool.linear()(r, c), tcp.rotation[r][c], 1e-6);
    double g[6];
    world.gravityTorques(q, g);
    const fw::Vector6d gf = fw::gravityTorques(m, qv);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(gf[i], g[i], 1e-3) << "joint " << i;
  }
}

TEST(FirmwareOnSim, HoldsHomeAgainstSimbodyGravity) {
  SimHarness h;
  h.hello();
  const Eigen::Isometry3d start = h.fw->toolPose();
  h.run(2000);
  EXPECT_LT((h.fw->toolPose().translation() - start.translation()).norm(), 1e-3);
  EXPECT_EQ(h.fw->faults(), 0u);
}

TEST(FirmwareOnSim, GripperClosesOnNothingAndOpens) {
  SimHarness h;
  h.hello();
  h.grip(apprentice_link_GripperCommand_Mode_MODE_CLOSE);
  EXPECT_FALSE(h.fw->gripper().contact());
  EXPECT_LT(h.world.gripperWidth_m(), 0.002);
  h.grip(apprentice_link_GripperCommand_Mode_MODE_OPEN);
  EXPECT_GT(h.world.gripperWidth_m(), 0.083);
}

TEST(FirmwareOnSim, CartesianMoveOnTheSimulatedArmIsAccurate) {
  SimHarness h;
  h.hello();
  Eigen::Isometry3d goal = h.fw->toolPose();
  goal.translation() += Eigen::Vector3d(0.05, 0.10, -0.15);
  h.moveTool(goal);
  h.run(300);
  const sim::RigidPose tcp = h.world.toolPose();
  const Eigen::Vector3d p(tcp.position_m[0], tcp.position_m[1], tcp.position_m[2]);
  EXPECT_LT((p - goal.translation()).norm(), 2e-3) << "sim TCP " << p.transpose();
}

}  // namespace
}  // namespace apprentice::hil

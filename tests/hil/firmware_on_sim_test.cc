// The real firmware core driving the Simbody arm in one process (lockstep, firmware time).
#include <gtest/gtest.h>

#include "tests/hil/sim_harness.h"

namespace apprentice::hil {
namespace {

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

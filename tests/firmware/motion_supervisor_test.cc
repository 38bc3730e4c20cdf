// The motion supervisor on its own: moves are checked before they start, the reference they
// give reaches the target along the planned path, and stop, e-stop and reset do what the
// motion state machine says. Only the reference is looked at (no servo loop).
#include "firmware/core/motion_supervisor.h"

#include <gtest/gtest.h>

#include "tests/firmware/host_peer.h"
#include "tests/firmware/parts_fixture.h"

namespace apprentice::fw {
namespace {

constexpr double kDt = 0.001;

struct MotionTest : testing::ArmOnFakeHal {
  MotionSupervisor motion{model, arm, params};
  double t = 0.0;
  void SetUp() override {
    ArmOnFakeHal::SetUp();
    motion.init();
  }
  apprentice_link_JointMove jointMove(const Vector6d& q) {
    apprentice_link_JointMove m = apprentice_link_JointMove_init_zero;
    m.position_rad_count = 6;
    for (int i = 0; i < 6; ++i) m.position_rad[i] = static_cast<float>(q[i]);
    return m;
  }
  /// Runs update() until the motion is idle (at most max_s); returns the time it took.
  double runToIdle(double max_s = 30.0) {
    const double t0 = t;
    double err = 0;
    while (motion.state() != apprentice_link_MotionState_MOTION_IDLE && t - t0 < max_s) {
      t += kDt;
      EXPECT_TRUE(motion.update(t, err));
    }
    return t - t0;
  }
};

TEST_F(MotionTest, JointMovesAreCheckedBeforeTheyStart) {
  apprentice_link_JointMove m = jointMove(testing::homePosture());
  m.position_rad_count = 5;
  EXPECT_EQ(motion.startJointMove(1, m, t).result, apprentice_link_Result_RESULT_INVALID);
  Vector6d q = testing::homePosture();
  q[2] = 3.13;  // inside the limit, not inside its margin
  EXPECT_EQ(motion.startJointMove(2, jointMove(q), t).result, apprentice_link_Result_RESULT_INVALID);
  m = jointMove(testing::homePosture());
  m.max_velocity_scale = 1.5f;
  EXPECT_EQ(motion.startJointMove(3, m, t).result, apprentice_link_Result_RESULT_INVALID);
  q = testing::homePosture();
  q[1] = 0.0;  // the arm stretched out sideways, the tool far outside the workspace
  EXPECT_EQ(motion.startJointMove(4, jointMove(q), t).result, apprentice_link_Result_RESULT_UNREACHABLE);
  EXPECT_EQ(motion.state(), apprentice_link_MotionState_MOTION_IDLE);
  const CommandResult there = motion.startJointMove(5, jointMove(testing::homePosture()), t);
  EXPECT_EQ(there.result, apprentice_link_Result_RESULT_OK);
  EXPECT_STREQ(there.detail, "already there");
}

TEST_F(MotionTest, AJointMoveReferenceReachesTheTargetWithinItsLimits) {
  Vector6d q = testing::homePosture();
  q[0] += 0.5;
  q[5] -= 0.3;
  ASSERT_EQ(motion.startJointMove(7, jointMove(q), t).result, apprentice_link_Result_RESULT_OK);
  EXPECT_EQ(motion.state(), apprentice_link_MotionState_MOTION_JOINT_MOVE);
  EXPECT_TRUE(motion.moving());
  Vector6d prev = motion.qRef();
  double fastest = 0;
  double err = 0;
  while (motion.state() == apprentice_link_MotionState_MOTION_JOINT_MOVE) {
    t += kDt;
    ASSERT_TRUE(motion.update(t, err));
    fastest = std::max(fastest, ((motion.qRef() - prev) / kDt).cwiseAbs().maxCoeff());
    prev = motion.qRef();
  }
  EXPECT_EQ(motion.result(), apprentice_link_Result_RESULT_OK);
  EXPECT_EQ(motion.seq(), 7u);
  EXPECT_LT((motion.qRef() - q).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LE(fastest, 3.15 * params.get(Param::kJointVelScale) + 1e-6);
}

TEST_F(MotionTest, ACartesianMoveReferenceStaysOnTheLine) {
  Eigen::Isometry3d goal = arm.tool();
  goal.translation() += Eigen::Vector3d(0.1, -0.05, -0.1);
  apprentice_link_Envelope e = testing::cartesianMoveEnvelope(goal);
  ASSERT_EQ(motion.startCartesianMove(3, e.body.cartesian_move, t).result, apprentice_link_Result_RESULT_OK);
  const Eigen::Vector3d a = arm.tool().translation(), b = goal.translation();
  double worst = 0, err = 0;
  while (motion.state() == apprentice_link_MotionState_MOTION_CARTESIAN_MOVE) {
    t += kDt;
    ASSERT_TRUE(motion.update(t, err));
    Kinematics k;
    forwardKinematics(model, motion.qRef(), k);
    const Eigen::Vector3d p = k.tool.translation();
    const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    worst = std::max(worst, (p - (a + s * (b - a))).norm());
  }
  EXPECT_EQ(motion.result(), apprentice_link_Result_RESULT_OK);
  EXPECT_LT(worst, 2e-3);
  Kinematics end;
  forwardKinematics(model, motion.qRef(), end);
  EXPECT_LT((end.tool.translation() - b).norm(), 1e-4);
  // Not a unit quaternion: refused.
  e.body.cartesian_move.target.qw = 2.0f;
  EXPECT_EQ(motion.startCartesianMove(4, e.body.cartesian_move, t).result, apprentice_link_Result_RESULT_INVALID);
}

TEST_F(MotionTest, StopBrakesAlongThePathAndResetWaitsForIt) {
  Vector6d q = testing::homePosture();
  q[0] += 1.0;
  ASSERT_EQ(motion.startJointMove(1, jointMove(q), t).result, apprentice_link_Result_RESULT_OK);
  double err = 0;
  for (int i = 0; i < 300; ++i) motion.update(t += kDt, err);
  motion.stop(t);
  EXPECT_TRUE(motion.stopping());
  EXPECT_FALSE(motion.reset());  // still stopping
  runToIdle();
  EXPECT_EQ(motion.result(), apprentice_link_Result_RESULT_STOPPED);
  EXPECT_LT(motion.qRef()[0], q[0] - 0.1);  // stopped short of the target
  EXPECT_GT(motion.qRef()[0], testing::homePosture()[0]);
  EXPECT_TRUE(motion.reset());
}

TEST_F(MotionTest, EStopAndFaultsHoldWhereTheArmIs) {
  motion.startTeleop(9);
  EXPECT_EQ(motion.state(), apprentice_link_MotionState_MOTION_TELEOP);
  fake.state.position_rad[0] = 0.2;  // the arm is somewhere else than the reference
  ASSERT_TRUE(arm.sense());
  motion.onFault(t);
  EXPECT_EQ(motion.state(), apprentice_link_MotionState_MOTION_IDLE);
  EXPECT_EQ(motion.result(), apprentice_link_Result_RESULT_STOPPED);
  EXPECT_EQ(motion.qRef()[0], 0.2);
  motion.enterFault();
  EXPECT_EQ(motion.state(), apprentice_link_MotionState_MOTION_FAULT);
  fake.state.position_rad[0] = 0.3;
  ASSERT_TRUE(arm.sense());
  motion.estop();
  EXPECT_EQ(motion.state(), apprentice_link_MotionState_MOTION_ESTOP);
  EXPECT_EQ(motion.qRef()[0], 0.3);
  EXPECT_TRUE(motion.reset());
  EXPECT_EQ(motion.state(), apprentice_link_MotionState_MOTION_IDLE);
}

}  // namespace
}  // namespace apprentice::fw

// Teleoperation on its own, on the fake HAL's arm: the hand's motion at 30 Hz becomes the
// tool reference's motion (at the glove's speed, capped), a quiet glove means no motion, the
// reference slides along the workspace's walls, and a fixture is needed to use one.
#include "firmware/core/teleoperation.h"

#include <gtest/gtest.h>

#include "tests/firmware/fixture_models.h"
#include "tests/firmware/parts_fixture.h"

namespace apprentice::fw {
namespace {

struct TeleopTest : testing::ArmOnFakeHal {
  VirtualFixture fixture;
  Teleoperation teleop{model, arm, params, fixture};
  Vector6d q_ref;
  uint64_t now_us = 0;
  void SetUp() override {
    ArmOnFakeHal::SetUp();
    q_ref = arm.q();
  }
  apprentice_link_Teleop command(float scale = 1.0f, bool use_fixture = false) {
    apprentice_link_Teleop t = apprentice_link_Teleop_init_zero;
    t.enable = true;
    t.scale = scale;
    t.use_fixture = use_fixture;
    return t;
  }
  Eigen::Vector3d tool() const {
    Kinematics k;
    forwardKinematics(model, q_ref, k);
    return k.tool.translation();
  }
  /// The hand moves at v (m/s) for duration_s: a glove sample every 1/30 s, a tick every ms.
  void handMoves(const Eigen::Vector3d& v, double duration_s, Eigen::Vector3d& hand) {
    const uint64_t end = now_us + static_cast<uint64_t>(duration_s * 1e6);
    uint64_t next_sample = now_us;
    while (now_us < end) {
      if (now_us >= next_sample) {
        hal::GloveReading g{};
        g.time_us = now_us;
        for (int k = 0; k < 3; ++k) g.sensor[0].position_m[k] = hand[k];
        g.sensor[0].quaternion[0] = 1.0;
        teleop.onGlove(g, true);
        next_sample += 33333;
      }
      now_us += 1000;
      hand += v * 1e-3;
      Vector6d q, qd;
      teleop.step(now_us, q_ref, q, qd);
      q_ref = q;
    }
  }
};

TEST_F(TeleopTest, StartIsChecked) {
  EXPECT_EQ(teleop.start(command(-1.0f), q_ref).result, apprentice_link_Result_RESULT_INVALID);
  apprentice_link_Teleop fast = command();
  fast.max_speed_m_s = 2.0f;
  EXPECT_EQ(teleop.start(fast, q_ref).result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_EQ(teleop.start(command(1.0f, true), q_ref).result, apprentice_link_Result_RESULT_REJECTED);
  ASSERT_EQ(fixture.set(*testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}}), proto::kFixtureSchemaHash),
            hal::Status::kOk);
  EXPECT_EQ(teleop.start(command(1.0f, true), q_ref).result, apprentice_link_Result_RESULT_OK);
}

TEST_F(TeleopTest, TheToolFollowsTheHandAndHoldsWhenTheGloveGoesQuiet) {
  ASSERT_EQ(teleop.start(command(2.0f), q_ref).result, apprentice_link_Result_RESULT_OK);
  const Eigen::Vector3d start = tool();
  Eigen::Vector3d hand(0.3, 0.0, 0.2);
  handMoves({0.0, 0.05, 0.0}, 1.0, hand);
  const Eigen::Vector3d moved = tool() - start;
  EXPECT_NEAR(moved.y(), 2.0 * 0.05 * 1.0, 0.015);  // scale 2, less the tracker's lag
  EXPECT_LT(std::abs(moved.x()) + std::abs(moved.z()), 2e-3);
  // No glove sample for more than 0.1 s: the reference holds.
  const Eigen::Vector3d before = tool();
  for (int i = 0; i < 300; ++i) {
    now_us += 1000;
    Vector6d q, qd;
    teleop.step(now_us, q_ref, q, qd);
    q_ref = q;
  }
  EXPECT_LT((tool() - before).norm(), 0.011);  // at most the 0.1 s before the glove counts as quiet
  Vector6d q, qd;
  teleop.step(now_us, q_ref, q, qd);
  EXPECT_EQ(qd.norm(), 0.0);
}

TEST_F(TeleopTest, TheReferenceSlidesAlongTheWorkspaceWalls) {
  const Eigen::Vector3d start = tool();
  ASSERT_TRUE(params.set(Param::kWorkspaceYMax_m, static_cast<float>(start.y() + 0.03)));
  ASSERT_EQ(teleop.start(command(), q_ref).result, apprentice_link_Result_RESULT_OK);
  Eigen::Vector3d hand(0.3, 0.0, 0.2);
  handMoves({0.0, 0.1, -0.05}, 1.5, hand);
  EXPECT_NEAR(tool().y(), start.y() + 0.03, 1e-4);  // stopped at the wall
  EXPECT_LT(tool().z(), start.z() - 0.05);          // and still moved along it
}

}  // namespace
}  // namespace apprentice::fw

// The parallel-jaw gripper part on its own, on the fake gripper: commands are checked, a close
// finds the object and squeezes it, the jaw speed comes from the width, and a board without
// a gripper answers "not supported".
#include "firmware/core/jaw_gripper.h"

#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>

#include "hal/fake/fake_hal.h"

namespace apprentice::fw {
namespace {

constexpr double kDt = 0.001;

apprentice_link_GripperCommand command(apprentice_link_GripperCommand_Mode mode, float width = 0, float force = 0) {
  apprentice_link_GripperCommand g = apprentice_link_GripperCommand_init_zero;
  g.mode = mode;
  g.width_m = width;
  g.force_n = force;
  return g;
}

TEST(FirmwareJawGripper, ABoardWithoutAGripperSaysSo) {
  JawGripper g;
  g.init(nullptr);
  EXPECT_FALSE(g.present());
  EXPECT_FALSE(g.sense(kDt));
  ParamTable params;
  const CommandResult r = g.command(1, command(apprentice_link_GripperCommand_Mode_MODE_CLOSE), params);
  EXPECT_EQ(r.result, apprentice_link_Result_RESULT_NOT_SUPPORTED);
  g.update(kDt);  // nothing to write to, nothing happens
}

TEST(FirmwareJawGripper, AModeNumberNoEnumeratorHasIsRefused) {
  // nanopb puts any number that arrives into the enum field (UBSan flags reading it as the
  // enum): the gripper reads it as an integer and refuses it.
  hal::fake::FakeGripper fake;
  JawGripper g;
  g.init(&fake);
  ParamTable params;
  apprentice_link_GripperCommand c = command(apprentice_link_GripperCommand_Mode_MODE_OPEN);
  const std::underlying_type_t<apprentice_link_GripperCommand_Mode> nine = 9;
  static_assert(sizeof(nine) == sizeof(c.mode), "the enum's underlying type has the enum's size");
  memcpy(&c.mode, &nine, sizeof(nine));
  const CommandResult r = g.command(1, c, params);
  EXPECT_EQ(r.result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_STREQ(r.detail, "unknown gripper mode");
}

TEST(FirmwareJawGripper, CommandsAreChecked) {
  hal::fake::FakeGripper fake;
  JawGripper g;
  g.init(&fake);
  ParamTable params;
  EXPECT_EQ(g.command(1, command(apprentice_link_GripperCommand_Mode_MODE_CLOSE, 0, -1), params).result,
            apprentice_link_Result_RESULT_INVALID);
  EXPECT_EQ(g.command(2, command(apprentice_link_GripperCommand_Mode_MODE_POSITION, 0.3f), params).result,
            apprentice_link_Result_RESULT_INVALID);
  EXPECT_EQ(g.command(3, command(static_cast<apprentice_link_GripperCommand_Mode>(9)), params).result,
            apprentice_link_Result_RESULT_INVALID);
  EXPECT_EQ(g.seq(), 0u);  // nothing refused was taken
  EXPECT_EQ(g.command(4, command(apprentice_link_GripperCommand_Mode_MODE_OPEN), params).result,
            apprentice_link_Result_RESULT_OK);
  EXPECT_EQ(g.seq(), 4u);
}

TEST(FirmwareJawGripper, ClosesOnTheObjectAndEstimatesTheJawSpeedFromTheWidth) {
  hal::fake::FakeGripper fake;
  fake.object_width_m = 0.04;
  JawGripper g;
  g.init(&fake);
  ParamTable params;
  ASSERT_EQ(g.command(1, command(apprentice_link_GripperCommand_Mode_MODE_CLOSE, 0, 30), params).result,
            apprentice_link_Result_RESULT_OK);
  double slowest = 0;
  for (int i = 0; i < 3000 && (i < 10 || g.control().moving()); ++i) {
    ASSERT_TRUE(g.sense(kDt));
    g.update(kDt);
    fake.step(kDt);
    slowest = std::min(slowest, g.reading().velocity_m_s);
  }
  EXPECT_FALSE(g.control().moving());
  EXPECT_TRUE(g.control().contact());
  EXPECT_NEAR(g.reading().width_m, 0.04, 0.003);
  EXPECT_NEAR(fake.command_n, -30.0, 3.0);  // squeezing with the commanded force
  EXPECT_LT(slowest, -0.01);                // it closed at a speed seen in the width
  g.hold();  // e-stop: an object held stays squeezed
  EXPECT_EQ(g.control().mode(), GripperControl::Mode::kClose);
}

}  // namespace
}  // namespace apprentice::fw

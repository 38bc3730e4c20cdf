// The safety part on its own: the latch, the checks of a control tick and the torque
// saturation count, on an arm of the fake HAL.
#include "firmware/core/safety.h"

#include <gtest/gtest.h>

#include "tests/firmware/parts_fixture.h"

namespace apprentice::fw {
namespace {

struct SafetyTest : testing::ArmOnFakeHal {
  Safety safety;
  testing::RecordingReporter report;
};

TEST_F(SafetyTest, EachFaultIsLatchedAndReportedOnceUntilReset) {
  EXPECT_EQ(safety.refusal(), nullptr);
  EXPECT_TRUE(safety.latch(apprentice_link_FaultCode_FAULT_HAL));
  EXPECT_FALSE(safety.latch(apprentice_link_FaultCode_FAULT_HAL));
  EXPECT_TRUE(safety.latch(apprentice_link_FaultCode_FAULT_WATCHDOG));
  EXPECT_EQ(safety.faults(), (1u << apprentice_link_FaultCode_FAULT_HAL) | (1u << apprentice_link_FaultCode_FAULT_WATCHDOG));
  EXPECT_STREQ(safety.refusal(), "fault latched: send Reset");
  safety.estop();
  EXPECT_TRUE(safety.estopped());
  EXPECT_STREQ(safety.refusal(), "e-stop latched: send Reset");
  EXPECT_NE(safety.faults() & (1u << apprentice_link_FaultCode_FAULT_ESTOP), 0u);
  safety.reset();
  EXPECT_EQ(safety.faults(), 0u);
  EXPECT_FALSE(safety.estopped());
  EXPECT_EQ(safety.refusal(), nullptr);
}

TEST_F(SafetyTest, ChecksJointLimitsSpeedsAndTheWorkspace) {
  safety.check(arm, params, false, 0, report);
  EXPECT_TRUE(report.raised.empty());
  fake.state.position_rad[2] = 3.2;   // beyond +3.14
  fake.state.velocity_rad_s[4] = -4.0;  // beyond 1.25 x 3.15
  ASSERT_TRUE(arm.sense());
  safety.check(arm, params, false, 0, report);
  ASSERT_GE(report.raised.size(), 2u);
  EXPECT_EQ(report.raised[0].code, apprentice_link_FaultCode_FAULT_JOINT_LIMIT);
  EXPECT_EQ(report.raised[0].joint, 2);
  EXPECT_EQ(report.raised[1].code, apprentice_link_FaultCode_FAULT_VELOCITY_LIMIT);
  EXPECT_EQ(report.raised[1].joint, 4);
  // The tool below the table: a workspace fault (the margin is 1 cm).
  report.raised.clear();
  testing::setUpArm(fake);
  ASSERT_TRUE(arm.sense());
  ASSERT_TRUE(params.set(Param::kWorkspaceZMin_m, static_cast<float>(arm.tool().translation().z() + 0.02)));
  safety.check(arm, params, false, 0, report);
  ASSERT_EQ(report.raised.size(), 1u);
  EXPECT_EQ(report.raised[0].code, apprentice_link_FaultCode_FAULT_WORKSPACE_LIMIT);
}

TEST_F(SafetyTest, WatchdogCountsLinkSilenceOnlyWhileMoving) {
  const uint64_t limit_us = static_cast<uint64_t>(params.get(Param::kWatchdog_ms) * 1000);
  safety.check(arm, params, false, 10 * limit_us, report);
  EXPECT_TRUE(report.raised.empty());
  safety.check(arm, params, true, limit_us, report);
  EXPECT_TRUE(report.raised.empty());
  safety.check(arm, params, true, limit_us + 1, report);
  ASSERT_EQ(report.raised.size(), 1u);
  EXPECT_EQ(report.raised[0].code, apprentice_link_FaultCode_FAULT_WATCHDOG);
}

TEST_F(SafetyTest, PersistentTorqueSaturationIsAFault) {
  Vector6d tau = Vector6d::Zero();
  tau[1] = 150.0;
  for (uint32_t i = 0; i < Safety::kSaturationFaultTicks; ++i) safety.countSaturation(1u << 1, tau, report);
  EXPECT_TRUE(report.raised.empty());
  safety.countSaturation(0, tau, report);  // one tick inside the limits starts the count over
  for (uint32_t i = 0; i < Safety::kSaturationFaultTicks; ++i) safety.countSaturation(1u << 1, tau, report);
  EXPECT_TRUE(report.raised.empty());
  safety.countSaturation(1u << 1, tau, report);
  ASSERT_EQ(report.raised.size(), 1u);
  EXPECT_EQ(report.raised[0].code, apprentice_link_FaultCode_FAULT_TORQUE_LIMIT);
  EXPECT_EQ(report.raised[0].joint, 1);
  EXPECT_EQ(report.raised[0].value, 150.0);
}

}  // namespace
}  // namespace apprentice::fw

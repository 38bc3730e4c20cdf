// What the firmware parts' unit tests share: an arm on the fake HAL with UR5-sized limits at
// the home posture, the firmware's view of it, and a FaultReporter that records what it is
// told.
#pragma once
#include <gtest/gtest.h>

#include <vector>

#include "firmware/core/arm_io.h"
#include "firmware/core/command_result.h"
#include "firmware/core/params.h"
#include "hal/fake/fake_hal.h"

namespace apprentice::fw::testing {

/// The home posture, rounded to floats as a JointMove carries it.
inline Vector6d homePosture() {
  Vector6d q;
  q << 0, -1.571f, 1.571f, -1.571f, -1.571f, 0;
  return q;
}

/// A fake arm at rest at home with the limits the firmware tests use.
inline void setUpArm(hal::fake::FakeArm& arm) {
  arm.state = {};
  for (int i = 0; i < 6; ++i) arm.state.position_rad[i] = homePosture()[i];
  for (int i = 0; i < 6; ++i) arm.lim[i] = {-6.28, 6.28, 3.15, i < 3 ? 150.0 : 28.0};
  arm.lim[2] = {-3.14, 3.14, 3.15, 150.0};
}

struct RaisedFault {
  apprentice_link_FaultCode code;
  int joint;
  double value;
};

struct RecordingReporter final : FaultReporter {
  std::vector<RaisedFault> raised;
  void raise(apprentice_link_FaultCode code, int joint, double value, const char*) override {
    raised.push_back({code, joint, value});
  }
};

/// A test with the firmware's view of a fake arm at home: its model, sensing and parameters.
struct ArmOnFakeHal : ::testing::Test {
  hal::fake::FakeArm fake;
  ArmModel model = ArmModel::ur5();
  ArmIo arm{model};
  ParamTable params;
  void SetUp() override {
    setUpArm(fake);
    ASSERT_EQ(arm.init(&fake), hal::Status::kOk);
  }
};

}  // namespace apprentice::fw::testing

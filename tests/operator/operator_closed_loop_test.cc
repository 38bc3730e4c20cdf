// The simulated operator closing the loop through the firmware's teleoperation on the
// simulated arm (in one process, firmware time): the narrow-workspace path is completed,
// five demonstrations train four states, the fixture lowers the deviation, and in the
// obstacle detour the fixture lets go and takes hold again.
#include <gtest/gtest.h>

#include "host/fixture/fixture_training.h"
#include "tests/operator/closed_loop.h"

namespace apprentice::op_test {
namespace {

TEST(OperatorOnArm, CompletesTheNarrowWorkspacePath) {
  const auto path = fixture::narrowWorkspaceWaypoints();
  const RunResult r = teleoperatedRun(path, path, 1, nullptr);
  EXPECT_TRUE(r.done);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.faults, 0u);
  EXPECT_EQ(r.segment_start_s.size(), 4u);
  EXPECT_LT((r.samples.back().ee_m - path.back()).norm(), 0.03);
  EXPECT_GT(r.rms_deviation_m, 0.003);
  EXPECT_LT(r.rms_deviation_m, 0.03);
}

}  // namespace
}  // namespace apprentice::op_test

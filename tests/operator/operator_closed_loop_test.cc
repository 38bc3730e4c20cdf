// The simulated operator closing the loop through the firmware's teleoperation on the
// simulated arm (in one process, firmware time): the narrow-workspace path is completed,
// five recorded demonstrations train four line states, the fixture holds the hand's sideways
// motion, lowers the RMS deviation by at least 30% and does not slow the operator down, and
// in the obstacle detour the fixture lets go within 0.5 s and takes hold again after it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "host/fixture/fixture_training.h"
#include "tests/operator/closed_loop.h"

namespace apprentice::op_test {
namespace {

using Eigen::Vector3d;

class OperatorOnArm : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto path = fixture::narrowWorkspaceWaypoints();
    demo_runs_ = new std::vector<RunResult>;
    std::vector<fixture::Demonstration> demos;
    for (uint64_t d = 0; d < 5; ++d) {
      demo_runs_->push_back(teleoperatedRun(path, path, 1000 + d, nullptr));
      demos.push_back(demonstration(demo_runs_->back()));
    }
    try {
      model_ = new fixture::FixtureModel(fixture::trainFixtureModel(demos));
    } catch (const std::exception& e) {
      ADD_FAILURE() << "training failed: " << e.what();
    }
  }
  static void TearDownTestSuite() {
    delete model_;
    delete demo_runs_;
    model_ = nullptr;
    demo_runs_ = nullptr;
  }
  static fixture::FixtureModel* model_;
  static std::vector<RunResult>* demo_runs_;
};
std::vector<RunResult>* OperatorOnArm::demo_runs_ = nullptr;
fixture::FixtureModel* OperatorOnArm::model_ = nullptr;

TEST_F(OperatorOnArm, EveryDemonstrationCompletesTheNarrowPathWithAHumanDeviation) {
  const auto path = fixture::narrowWorkspaceWaypoints();
  ASSERT_NE(demo_runs_, nullptr);
  for (size_t d = 0; d < demo_runs_->size(); ++d) {
    const RunResult& r = (*demo_runs_)[d];
    EXPECT_TRUE(r.done) << d;
    EXPECT_FALSE(r.timed_out) << d;
    EXPECT_EQ(r.faults, 0u) << d;
    EXPECT_EQ(r.segment_start_s.size(), 4u) << d;
    // Done once the operator sees the EE within 1.5 cm (it sees it late, predicting half).
    EXPECT_LT((r.samples.back().ee_m - path.back()).norm(), 0.03) << d;
    // The "about 2 cm" of unintended motion (drift), corrected by a person watching.
    EXPECT_GT(r.rms_deviation_m, 0.01) << d;
    EXPECT_LT(r.rms_deviation_m, 0.03) << d;
    EXPECT_LT(r.max_deviation_m, 0.08) << d;
    // 0.95 m at about 0.12 m/s.
    EXPECT_GT(r.duration_s, 6.0) << d;
    EXPECT_LT(r.duration_s, 16.0) << d;
  }
}

TEST_F(OperatorOnArm, FiveDemonstrationsTrainTheFourLineStates) {
  ASSERT_NE(model_, nullptr);
  ASSERT_EQ(model_->states_size(), 4);
  const Vector3d lines[4] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, -1}};
  for (const Vector3d& line : lines) {
    double best = -1;
    for (const auto& s : model_->states())
      best = std::max(best, line.dot(Vector3d(s.direction(0), s.direction(1), s.direction(2))));
    EXPECT_GT(best, std::cos(12.0 * M_PI / 180)) << "no state within 12 deg of " << line.transpose();
  }
}

/// Sideways (perpendicular to +y) motion of the EE and of the hand over a straight +y run,
/// summed over 0.5 s steps once the fixture has had 1 s to take hold.
void sidewaysMotion(const RunResult& r, double& ee_m, double& hand_m) {
  ee_m = hand_m = 0;
  for (size_t i = 25; i < r.samples.size(); i += 25) {
    const RunSample& a = r.samples[i - 25];
    const RunSample& b = r.samples[i];
    if (a.t_s < 1.0) continue;
    const Vector3d de = b.ee_m - a.ee_m, dh = b.hand_m - a.hand_m;
    ee_m += std::hypot(de.x(), de.z());
    hand_m += std::hypot(dh.x(), dh.z());
  }
}

TEST_F(OperatorOnArm, TheFixtureHoldsTheHandsSidewaysMotionAndIsNotSlower) {
  ASSERT_NE(model_, nullptr);
  const std::vector<Vector3d> line = {{0.40, -0.30, 0.10}, {0.40, 0.30, 0.10}};
  double free_duration = 0, fixture_duration = 0;
  for (uint64_t seed : {1, 2}) {
    const RunResult free = teleoperatedRun(line, line, seed, nullptr);
    const RunResult fix = teleoperatedRun(line, line, seed, model_);
    ASSERT_TRUE(free.done && !free.timed_out) << seed;
    ASSERT_TRUE(fix.done && !fix.timed_out) << seed;
    EXPECT_EQ(fix.faults, 0u);
    double ee_free, hand_free, ee_fix, hand_fix;
    sidewaysMotion(free, ee_free, hand_free);
    sidewaysMotion(fix, ee_fix, hand_fix);
    // Without the fixture the EE moves sideways as the hand does (plus the glove's noise:
    // measured 1.12 and 1.07 for seeds 1, 2); with it clearly less (0.79 and 0.63; a steady
    // sideways push alone would be cut to about 0.3 at k = 0.8, but the learned line is a few
    // degrees off and the operator pushes back harder against the fixture).
    EXPECT_GT(ee_free / hand_free, 0.95) << seed;
    EXPECT_LT(ee_fix / hand_fix, 0.85) << seed;
    EXPECT_LT(ee_fix / hand_fix, ee_free / hand_free - 0.2) << seed;
    free_duration += free.duration_s;
    fixture_duration += fix.duration_s;
  }
  // Eq. 2.2 keeps the speed: the fixture does not slow the operator down.
  EXPECT_LT(fixture_duration, 1.05 * free_duration);
}

TEST_F(OperatorOnArm, ObstacleTheFixtureLetsGoAndTakesHoldAgain) {
  ASSERT_NE(model_, nullptr);
  const auto narrow = fixture::narrowWorkspaceWaypoints();
  const auto detour = obstacleDetour();
  // Seeds 2 and 3; over seeds 1-40 (docs/operator.md) k fell within 0.5 s on all 40 (0.10
  // to 0.40 s) and was back at >= 0.7 on the 10 cm +y line on all 40.
  for (uint64_t seed : {2, 3}) {
    const RunResult r = teleoperatedRun(detour, narrow, seed, model_);
    ASSERT_TRUE(r.done) << seed;
    EXPECT_FALSE(r.timed_out) << seed;
    EXPECT_EQ(r.faults, 0u);
    ASSERT_EQ(r.segment_start_s.size(), detour.size() - 1) << seed;
    EXPECT_LT((r.samples.back().ee_m - detour.back()).norm(), 0.03) << seed;
    // On the first +y line the fixture holds (k >= 0.7) ...
    EXPECT_GE(maxKOn(r, 0), 0.7f) << seed;
    // ... k falls to 0.6 or below within 0.5 s of the operator turning onto the lift ...
    const double t_drop = kDropTime(r, 1);
    EXPECT_GE(t_drop, 0.0) << seed << ": k never fell to 0.6";
    EXPECT_LE(t_drop, 0.5) << seed;
    // ... and on the +y line after the box the fixture takes hold again.
    EXPECT_GE(maxKOn(r, 4), 0.7) << seed;
  }
}

/// The model of the kinematic-loop tests: five kinematic demonstrations of the narrow path
/// (operator seeds 1000-1004), trained once.
const fixture::FixtureModel& kinematicModel() {
  static const fixture::FixtureModel model = [] {
    const auto path = fixture::narrowWorkspaceWaypoints();
    std::vector<fixture::Demonstration> demos;
    for (uint64_t d = 0; d < 5; ++d) demos.push_back(demonstration(kinematicRun(path, path, 1000 + d, nullptr)));
    return fixture::trainFixtureModel(demos);
  }();
  return model;
}

/// The obstacle over 20 seeds in the kinematic loop: with the estimate at every glove sample
/// (the firmware's default) k falls to 0.6 or below within 0.5 s of the turn onto the lift on
/// every seed. Only at the dead-zone steps, the HMM can go from sure of +y to sure of the
/// lift (a trained line, in the trained order) in one step and never doubt.
TEST(OperatorKinematic, ObstacleKFallsWithinHalfASecondOnEverySeed) {
  const auto narrow = fixture::narrowWorkspaceWaypoints();
  const fixture::FixtureModel& model = kinematicModel();
  ASSERT_EQ(model.states_size(), 4);
  const auto detour = obstacleDetour();
  int in_time[2] = {0, 0};
  double slowest = 0;
  for (const fixture::StateUpdate update : {fixture::StateUpdate::kPerSample, fixture::StateUpdate::kDeadZone}) {
    stateUpdate() = update;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      const RunResult r = kinematicRun(detour, narrow, seed, &model);
      ASSERT_TRUE(r.done && !r.timed_out) << seed;
      const double t = kDropTime(r, 1);
      const bool ok = t >= 0 && t <= 0.5;
      in_time[update == fixture::StateUpdate::kDeadZone] += ok;
      if (update == fixture::StateUpdate::kPerSample) {
        EXPECT_TRUE(ok) << "seed " << seed << ": k fell to 0.6 after " << t << " s";
        slowest = std::max(slowest, t);
        EXPECT_GE(maxKOn(r, 4), 0.7) << seed;  // and takes hold again after the box
      }
    }
  }
  stateUpdate() = fixture::StateUpdate::kPerSample;
  std::printf("k <= 0.6 within 0.5 s: %d/20 at every sample (slowest %.2f s), %d/20 at dead-zone steps\n",
              in_time[0], slowest, in_time[1]);
  EXPECT_LT(in_time[1], 20);  // measured 19/20 (seed 10: 0.83 s)
}

/// The target (section 2.6): RMS deviation from the path at least 30% lower with the
/// fixture, without slower runs. On the arm for seeds 1-5 (seeds 1-40 in docs/operator.md).
TEST_F(OperatorOnArm, FixtureLowersTheRmsDeviationByThirtyPercent) {
  ASSERT_NE(model_, nullptr);
  const auto path = fixture::narrowWorkspaceWaypoints();
  double free_rms = 0, fix_rms = 0, free_s = 0, fix_s = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const RunResult free = teleoperatedRun(path, path, seed, nullptr);
    const RunResult fix = teleoperatedRun(path, path, seed, model_);
    ASSERT_TRUE(free.done && fix.done) << seed;
    free_rms += free.rms_deviation_m;
    fix_rms += fix.rms_deviation_m;
    free_s += free.duration_s;
    fix_s += fix.duration_s;
  }
  // Measured: 1.93 cm without, 1.17 cm with the fixture (0.61); durations 9.2 / 7.7 s.
  std::printf("arm seeds 1-5: RMS %.2f / %.2f cm (%.3f), durations %.1f / %.1f s\n", 100 * free_rms / 5,
              100 * fix_rms / 5, fix_rms / free_rms, free_s / 5, fix_s / 5);
  EXPECT_LT(fix_rms, 0.7 * free_rms) << "free " << free_rms / 5 << " m, fixture " << fix_rms / 5 << " m";
  EXPECT_LT(fix_s, 1.05 * free_s);
}

/// The same target over 20 seeds in the kinematic loop (the operator, the glove's noise, the
/// firmware's hand tracker and the host reference fixture; an EE that integrates the output
/// exactly), which agrees with the arm to a point or two and runs in a second. The operator's
/// crossover adaptation is what makes it: without it the reduction is 23.8% on these seeds,
/// and with the turns read as sideways response 31.6% (docs/operator.md).
TEST(OperatorKinematic, FixtureLowersTheRmsDeviationByThirtyPercentOverTwentySeeds) {
  const auto path = fixture::narrowWorkspaceWaypoints();
  const fixture::FixtureModel& model = kinematicModel();
  ASSERT_EQ(model.states_size(), 4);
  auto reduction = [&](const sim::TeleoperatorOptions& o, double* duration_ratio) {
    double free_rms = 0, fix_rms = 0, free_s = 0, fix_s = 0;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      const RunResult free = kinematicRun(path, path, seed, nullptr, o);
      const RunResult fix = kinematicRun(path, path, seed, &model, o);
      EXPECT_TRUE(free.done && fix.done && !free.timed_out && !fix.timed_out) << seed;
      free_rms += free.rms_deviation_m;
      fix_rms += fix.rms_deviation_m;
      free_s += free.duration_s;
      fix_s += fix.duration_s;
    }
    if (duration_ratio) *duration_ratio = fix_s / free_s;
    return 1.0 - fix_rms / free_rms;
  };
  double duration_ratio = 0;
  const double full = reduction({}, &duration_ratio);
  std::printf("kinematic seeds 1-20: RMS %.1f%% lower, duration ratio %.2f\n", 100 * full, duration_ratio);
  EXPECT_GE(full, 0.30);            // measured 44.7%
  EXPECT_LT(duration_ratio, 1.0);   // measured 0.84
  sim::TeleoperatorOptions fooled;
  fooled.adaptation_settle_s = 0.0;
  const double fooled_r = reduction(fooled, nullptr);
  EXPECT_GT(full - fooled_r, 0.08);  // measured 13 points (31.6%)
  sim::TeleoperatorOptions fixed;
  fixed.adaptation_time_s = 0.0;
  const double fixed_r = reduction(fixed, nullptr);
  std::printf("without the settle window %.1f%%, without adaptation %.1f%%\n", 100 * fooled_r, 100 * fixed_r);
  EXPECT_GT(full - fixed_r, 0.12);   // measured 21 points (23.8%)
}

}  // namespace
}  // namespace apprentice::op_test

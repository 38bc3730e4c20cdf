// fixture run and fixture eval as library functions (host/fixture_robot/fixture_experiment.h,
// fixture_evaluation.h) over the link with the simulated operator, on the smallest settings
// that still give every kind of figure: their reports' figures, and their JSON keys as the
// command line prints them against tests/cli/report_keys/.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "host/cli/report_output.h"
#include "host/fixture/fixture_model.h"
#include "host/fixture/fixture_training.h"
#include "host/fixture/synthetic_operator.h"
#include "host/fixture_robot/fixture_evaluation.h"
#include "host/fixture_robot/fixture_experiment.h"
#include "tests/cli/report_keys.h"

namespace apprentice::fixture_robot {
namespace {

void expectKeys(const google::protobuf::Message& report, const std::string& name) {
  const auto got = test::keyPaths(cli::reportJson(report));
  const auto want = test::expectedKeyPaths(name);
  ASSERT_FALSE(want.empty()) << name;
  EXPECT_EQ(got, want) << "keys not printed any more:\n"
                       << test::missingFrom(want, got) << "keys not printed before:\n" << test::missingFrom(got, want);
}

// A rate the report gives, when it gives one.
void expectShare(bool has, const google::protobuf::DoubleValue& v, const std::string& what) {
  if (!has) return;
  EXPECT_GE(v.value(), 0.0) << what;
  EXPECT_LE(v.value(), 1.0) << what;
}

// A model of the line states of `following`, learned from synthetic demonstrations (fast).
std::string syntheticModel() {
  std::vector<fixture::Demonstration> demos;
  for (int d = 0; d < 5; ++d)
    demos.push_back(fixture::syntheticDemonstration(fixture::narrowWorkspaceWaypoints(), {}, 200 + d));
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("fixture_report_model_" + std::to_string(getpid()) + ".pb")).string();
  fixture::saveFixtureModel(path, fixture::trainFixtureModel(demos));
  return path;
}

TEST(fixture_robot_report, RunOnTheObstacleWithTheFixture) {
  FixtureRunOptions o;
  o.model = syntheticModel();
  o.scenario = "obstacle";
  o.seed = 3;
  const FixtureRunReport r = runFixtureExperiment(o);
  std::filesystem::remove(o.model);
  EXPECT_EQ(r.scenario(), "obstacle");
  EXPECT_EQ(r.seed(), 3u);
  EXPECT_TRUE(r.fixture());
  EXPECT_EQ(r.estimate(), "firmware telemetry");
  const int n = static_cast<int>(r.samples());
  EXPECT_GT(n, 300);
  ASSERT_EQ(r.time_s_size(), n);
  ASSERT_EQ(r.states_size(), n);
  ASSERT_EQ(r.k_size(), n);
  for (int i = 0; i < n; ++i) {
    EXPECT_GE(r.k(i), 0.0);
    EXPECT_LE(r.k(i), 1.0);
    if (i) {
      EXPECT_GE(r.time_s(i), r.time_s(i - 1));
    }
    EXPECT_GE(r.states(i), -1);
    EXPECT_LT(r.states(i), r.state_directions().values_size());
  }
  EXPECT_EQ(r.state_directions().values_size(), 4);
  const RunFiguresReport& f = r.figures();
  EXPECT_GT(f.rms_deviation_m(), 0.0);
  EXPECT_GE(f.max_deviation_m(), f.rms_deviation_m());
  EXPECT_GT(f.duration_s(), 3.0);
  ASSERT_TRUE(f.has_detour());
  const DetourReport& d = f.detour_figures().detour();
  EXPECT_EQ(d.leave_segment(), 1);
  EXPECT_TRUE(d.has_leave_time_s());
  EXPECT_TRUE(d.has_k_drop_within_0_5_s());  // the fixture's own figures are given with it
  EXPECT_TRUE(d.has_regained());
  EXPECT_FALSE(f.has_agreement());           // no state agreement on a detour
  expectKeys(r, "fixture_run");
}

TEST(fixture_robot_report, FiguresThatDoNotApplyAreUnset) {
  RunFigures f;
  f.rms_deviation_m = 0.02;
  f.has_detour = true;
  f.leave_segment = 1;
  f.leave_time_s = 2.0;
  f.release_s = 0.3;  // k never fell (k_drop_s NaN), the fixture let go by its state
  f.detour_reach_m = 0.09;
  const RunFiguresReport on = figuresReport(f, true);
  EXPECT_EQ(on.rms_deviation_m(), 0.02);
  ASSERT_TRUE(on.has_detour_figures());
  const DetourReport& d = on.detour_figures().detour();
  EXPECT_FALSE(d.has_return_segment());
  EXPECT_FALSE(d.has_return_time_s());
  EXPECT_FALSE(d.has_k_drop_s());
  EXPECT_FALSE(d.k_drop_within_0_5_s().value());
  EXPECT_TRUE(d.has_k_drop_within_0_5_s());
  EXPECT_EQ(d.release_s().value(), 0.3);
  EXPECT_TRUE(d.released_within_0_5_s().value());
  EXPECT_TRUE(d.has_regained());
  EXPECT_FALSE(d.has_regain_s());
  EXPECT_FALSE(on.has_agreement());
  // Without the fixture its own figures do not apply.
  const RunFiguresReport off_report = figuresReport(f, false);  // kept: off refers into it
  const DetourReport& off = off_report.detour_figures().detour();
  EXPECT_FALSE(off.has_release_s());
  EXPECT_FALSE(off.has_released_within_0_5_s());
  EXPECT_FALSE(off.has_regained());
  EXPECT_EQ(off.leave_time_s().value(), 2.0);
  // No detour: no detour figures; state agreement when judged.
  RunFigures g;
  g.state_agreement = {1.0, 0.8};
  g.right_states = true;
  const RunFiguresReport line = figuresReport(g, true);
  EXPECT_FALSE(line.has_detour_figures());
  ASSERT_EQ(line.agreement().state_agreement_size(), 2);
  EXPECT_TRUE(line.agreement().right_states());
}

TEST(fixture_robot_report, EvaluationReportOfRowsAndAFailedRun) {
  Evaluation ev;
  SeedResult s;
  s.seed = 1;
  s.states = 4;
  ExperimentRun ok;
  ok.experiment = "following";
  ok.figures.rms_deviation_m = 0.02;
  ok.figures.duration_s = 8;
  ExperimentRun failed = ok;
  failed.fixture = true;
  failed.error = "lost the link";
  s.runs = {ok, failed};
  ev.seeds = {s};
  ev.rows = summarizeEvaluation(ev.seeds, {"following"});
  EvaluationOptions o;
  o.seeds = 1;
  const FixtureEvalReport r = evaluationReport(ev, o);
  ASSERT_EQ(r.rows_size(), 2);
  EXPECT_EQ(r.rows(0).runs(), 1u);
  EXPECT_EQ(r.rows(0).mean_rms_deviation_m().value(), 0.02);
  EXPECT_EQ(r.rows(1).failed(), 1u);
  EXPECT_FALSE(r.rows(1).has_mean_rms_deviation_m());  // no run gave figures
  ASSERT_EQ(r.comparison_size(), 1);
  EXPECT_FALSE(r.comparison(0).has_rms_reduction());
  ASSERT_EQ(r.seeds_size(), 1);
  EXPECT_FALSE(r.seeds(0).has_error());
  EXPECT_TRUE(r.seeds(0).runs(0).has_figures());
  EXPECT_FALSE(r.seeds(0).runs(0).has_error());
  EXPECT_FALSE(r.seeds(0).runs(1).has_figures());
  EXPECT_EQ(r.seeds(0).runs(1).error().value(), "lost the link");
  EXPECT_EQ(r.seed_count(), 1u);
  EXPECT_EQ(r.demos(), 5u);
}

TEST(fixture_robot_report, BadRunOptionsAreRefusedBeforeARobotStarts) {
  FixtureRunOptions o;
  o.model = "/nonexistent/model.pb";
  o.scenario = "following";
  o.seed = -1;
  EXPECT_THROW(runFixtureExperiment(o), Error);
  o.seed = int64_t{1} << 33;
  EXPECT_THROW(runFixtureExperiment(o), Error);
  o.seed = 1;
  EXPECT_THROW(runFixtureExperiment(o), Error);  // the model file
  EvaluationOptions e;
  e.seeds = 0;
  EXPECT_THROW(runFixtureEvaluation(e), Error);
}

// One seed, one demonstration for its model, a path without and one with a detour.
TEST(fixture_robot_report, EvaluationOfOneSeed) {
  EvaluationOptions o;
  o.seeds = 1;
  o.demos = 1;
  o.workers = 1;
  o.experiments = {"following", "obstacle"};
  const FixtureEvalReport r = runFixtureEvaluation(o);
  EXPECT_EQ(r.seed_count(), 1u);
  EXPECT_EQ(r.demos(), 1u);
  EXPECT_LE(r.four_state_models(), 1u);
  ASSERT_EQ(r.rows_size(), 4);  // per experiment: off, on
  for (int i = 0; i < 4; ++i) {
    const FixtureEvalRow& row = r.rows(i);
    EXPECT_EQ(row.experiment(), i < 2 ? "following" : "obstacle");
    EXPECT_EQ(row.fixture(), i % 2 == 1);
    EXPECT_EQ(row.runs() + row.failed(), 1u);
    expectShare(row.has_completed(), row.completed(), "completed");
    expectShare(row.has_right_states(), row.right_states(), "right_states");
    expectShare(row.has_k_drop_within_0_5_s(), row.k_drop_within_0_5_s(), "k drop");
    expectShare(row.has_detour_completed(), row.detour_completed(), "detour");
    // Detour figures only for the obstacle, the fixture's own only with the fixture.
    if (i < 2) {
      EXPECT_FALSE(row.has_detour_completed());
    }
    if (i % 2 == 0) {
      EXPECT_FALSE(row.has_regained());
    }
  }
  ASSERT_EQ(r.comparison_size(), 2);
  EXPECT_EQ(r.comparison(1).experiment(), "obstacle");
  ASSERT_EQ(r.seeds_size(), 1);
  const FixtureEvalSeed& s = r.seeds(0);
  EXPECT_EQ(s.seed(), 1u);
  EXPECT_FALSE(s.has_error()) << s.error().value();
  ASSERT_EQ(s.runs_size(), 4);
  for (const auto& run : s.runs()) {
    EXPECT_FALSE(run.has_error()) << run.experiment() << ": " << run.error().value();
    EXPECT_EQ(run.figures().has_detour(), run.experiment() == "obstacle");
    EXPECT_EQ(run.operator_seed(), run.experiment() == "following" ? 1500u : 1501u);
  }
  // A row's mean of one run is that run's figure.
  EXPECT_DOUBLE_EQ(r.rows(1).mean_rms_deviation_m().value(), s.runs(1).figures().rms_deviation_m());
  expectKeys(r, "fixture_eval");
}

}  // namespace
}  // namespace apprentice::fixture_robot

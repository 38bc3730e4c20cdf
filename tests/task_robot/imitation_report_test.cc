// task eval-robot as a library function (host/task_robot/imitation_experiment.h): one task of
// the imitation experiment on the unpaced simulated arm, its report and its JSON keys as the
// command line prints them (tests/cli/report_keys/task_eval_robot.txt); and the options.
#include <gtest/gtest.h>

#include "common/error.h"
#include "host/cli/report_output.h"
#include "host/task_robot/imitation_experiment.h"
#include "tests/cli/report_keys.h"
#include "tests/task_robot/unpaced_robot.h"

namespace apprentice::task_robot {
namespace {

TEST(task_robot_report, OneTaskOfTheImitationExperiment) {
  UnpacedRobot robot;
  ImitationOptions o;
  o.tasks = {{1, 2}};
  o.perception = Perception::kGroundTruth;
  int progress = 0;
  const ImitationReport r = runImitationEvaluation(robot.client, robot.sim, o, [&](const ExperimentTask& t) {
    EXPECT_EQ(t.source, 0);
    EXPECT_EQ(t.target, 1);
    ++progress;
  });
  EXPECT_EQ(progress, 1);
  EXPECT_EQ(r.perception(), "ground-truth");
  EXPECT_EQ(r.runs(0).run().perception(), "ground-truth");
  EXPECT_EQ(r.tasks(), 1u);
  EXPECT_LE(r.successes(), r.tasks());
  EXPECT_DOUBLE_EQ(r.success_rate(), r.successes() / 1.0);
  unsigned outcomes = 0;
  for (const auto& [name, count] : r.outcomes()) outcomes += count;
  EXPECT_EQ(outcomes, r.tasks());
  ASSERT_EQ(r.runs_size(), 1);
  const ImitationRun& run = r.runs(0);
  EXPECT_EQ(run.source(), 1u);
  EXPECT_EQ(run.target(), 2u);
  EXPECT_EQ(run.run().success(), r.successes() == 1);
  EXPECT_EQ(run.run().success(), !run.run().has_reason());
  EXPECT_FALSE(run.run().has_wall_time_s());  // the experiment times all tasks together
  EXPECT_GE(run.run().steps_size(), 6);       // three objects, each picked and put down
  EXPECT_EQ(run.run().objects_size(), 3);
  EXPECT_DOUBLE_EQ(r.sim_time_s(), run.run().sim_time_s());
  EXPECT_GT(r.sim_time_s(), 0.0);
  ASSERT_EQ(r.table().values_size(), 6);
  for (int i = 0; i < 6; ++i) {
    const auto& row = r.table().values(i).list_value();
    ASSERT_EQ(row.values_size(), 6);
    for (int j = 0; j < 6; ++j)
      EXPECT_EQ(row.values(j).string_value(), i == 0 && j == 1 ? run.run().outcome() : "-") << i << ", " << j;
  }
  const auto got = test::keyPaths(cli::reportJson(r));
  const auto want = test::expectedKeyPaths("task_eval_robot");
  EXPECT_EQ(got, want) << "keys not printed any more:\n"
                       << test::missingFrom(want, got) << "keys not printed before:\n" << test::missingFrom(got, want);
}

TEST(task_robot_report, TaskPairsAndOptionsAreChecked) {
  EXPECT_EQ(parseTaskPairs("1-2,5-3"), (std::vector<std::pair<int, int>>{{1, 2}, {5, 3}}));
  EXPECT_THROW(parseTaskPairs(""), Error);
  EXPECT_THROW(parseTaskPairs("1-2,x"), Error);
  EXPECT_THROW(parseTaskPairs("1-2-3"), Error);
  ImitationOptions o;
  EXPECT_NO_THROW(validateImitationOptions(o));
  o.tasks = {{1, 1}};
  EXPECT_THROW(validateImitationOptions(o), Error);
  o.tasks = {{0, 2}};
  EXPECT_THROW(validateImitationOptions(o), Error);
  o.tasks = {{1, 7}};
  EXPECT_THROW(validateImitationOptions(o), Error);
  o.tasks = {};
  o.max_replans = 21;
  EXPECT_THROW(validateImitationOptions(o), Error);
}

}  // namespace
}  // namespace apprentice::task_robot

// One end-to-end run on the simulated robot (apprentice-firmware at --speedup 2): a
// two-object task is planned, executed, checked; then one object is moved away from its goal
// (as a slipping object or a person would, an F2 failure) and the run re-plans and fixes it.
// Every wait is on firmware acks and telemetry, never a sleep.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/pick_place.h"
#include "host/robot/sim_process.h"
#include "host/task_robot/imitation_experiment.h"
#include "host/task_robot/task_execution.h"
#include "proto/task.pb.h"
#include "tests/task_robot/unpaced_robot.h"

namespace apprentice::task_robot {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(task_robot_run, TwoObjectTaskOnTheSimulatedArmReplansAfterAnObjectWasMoved) {
  task::SceneSpec spec = robotSceneSpec();
  spec.mutable_objects()->RemoveLast();  // box and block only
  task::Scene scene = task::sceneFromSpec(spec, "test");
  ASSERT_EQ(scene.objects.size(), 2u);
  scene.objects[0].pose = {-0.55, -0.18, 0.0};
  scene.objects[1].pose = {-0.55, 0.02, 0.0};
  // The box goes where the block stands, the block to a new place: the order matters.
  scene.objects[0].target = task::Pose2{-0.55, 0.02, 30 * kDeg};
  scene.objects[1].target = task::Pose2{-0.42, -0.12, 90 * kDeg};

  robot::SimProcessOptions po;
  po.speedup = 2.0;
  robot::SimProcess proc(po);
  link::LinkClient client;
  client.open(proc.linkUrl());
  link::SimClient sim(proc.simUrl());
  sim.loadScene(simSceneFor(scene));

  RunOptions opt;
  opt.max_replans = 2;
  int calls = 0;
  opt.after_execution = [&](int plan_index) {
    ++calls;
    if (plan_index != 0) return;
    // Someone moves the block 5 cm off its goal after the first plan was executed.
    task::Scene moved = scene;
    for (const auto& p : sim.getPoses())
      for (auto& o : moved.objects)
        if (o.name == p.name()) o.pose = tablePoseOf(robot::toIsometry(p.pose()));
    moved.objects[1].pose.y_m += 0.05;
    sim.loadScene(simSceneFor(moved));
  };
  const RunResult r = runTask(client, sim, scene, {}, opt);
  EXPECT_TRUE(r.success) << outcomeName(r.outcome) << ": " << r.reason;
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
  EXPECT_EQ(r.plans, 2);
  EXPECT_EQ(r.replans, 1);
  EXPECT_EQ(calls, 2);
  // First plan: the block leaves before the box takes its place; then the re-plan moves
  // only the block.
  std::string listing;
  for (const auto& s : r.steps) listing += std::to_string(s.plan_index) + " " + s.text + "\n";
  for (const auto& e : r.events) listing += e + "\n";
  ASSERT_EQ(r.steps.size(), 6u) << listing;
  EXPECT_EQ(r.steps[0].op, "pickUp");
  EXPECT_EQ(r.steps[0].object, "block");
  EXPECT_EQ(r.steps[3].object, "box");
  EXPECT_EQ(r.steps[3].op, "putDown");
  EXPECT_EQ(r.steps[4].plan_index, 1);
  EXPECT_EQ(r.steps[4].object, "block");
  EXPECT_EQ(r.steps[5].op, "putDown");
  for (const auto& s : r.steps) EXPECT_TRUE(s.completed) << s.text;
  ASSERT_EQ(r.objects.size(), 2u);
  for (const auto& o : r.objects) {
    EXPECT_LE(o.position_error_m, 0.01) << o.name;
    EXPECT_LE(o.yaw_error_deg, 5.0) << o.name;
    EXPECT_TRUE(o.within_tolerance);
  }
  EXPECT_GT(r.sim_time_s, 1.0);
}

}  // namespace
}  // namespace apprentice::task_robot

// The full 30-task experiment is an evaluation, not a test (minutes of simulation): run it
// with `apprentice task eval-robot`, or here with --gtest_also_run_disabled_tests. It
// asserts only that every task ran to an outcome.
namespace apprentice::task_robot {
namespace {
TEST(task_robot_run, DISABLED_ImitationExperimentUnpaced) {
  UnpacedRobot robot;
  // TASK_ROBOT_SHARD=k/n runs every n-th task from the k-th (to spread the run over processes).
  std::vector<std::pair<int, int>> pairs;
  int k = 0, n = 1;
  if (const char* shard = std::getenv("TASK_ROBOT_SHARD")) {
    ASSERT_EQ(std::sscanf(shard, "%d/%d", &k, &n), 2);
  }
  int index = 0;
  for (int s = 0; s < 6; ++s)
    for (int t = 0; t < 6; ++t)
      if (s != t && index++ % n == k) pairs.push_back({s, t});
  const ExperimentResult res = runImitationExperiment(robot.client, robot.sim, RunOptions{}, pairs, [](const ExperimentTask& t) {
    std::printf("task %d -> %d: %s replans %d sim %.1f s%s%s\n", t.source + 1, t.target + 1,
                outcomeName(t.result.outcome), t.result.replans, t.result.sim_time_s,
                t.result.reason.empty() ? "" : ": ", t.result.reason.c_str());
    for (const auto& e : t.result.events) std::printf("    %s\n", e.c_str());
    std::fflush(stdout);
  });
  EXPECT_EQ(res.tasks.size(), pairs.size());
  std::printf("%d of %zu succeeded, %d re-plans, %.0f s sim\n", res.successes, res.tasks.size(), res.replans,
              res.sim_time_s);
}

// A reduced imitation experiment that runs in ctest: every tenth of the 30 (source, target)
// pairs in the experiment's order, chosen by position and not by outcome (1 -> 2, 3 -> 1,
// 5 -> 1). The full experiment succeeds 30 of 30 (README); the test asserts every one of the
// three succeeds.
TEST(task_robot_run, ReducedImitationExperimentUnpaced) {
  UnpacedRobot robot;
  std::vector<std::pair<int, int>> pairs;
  int index = 0;
  for (int s = 0; s < 6; ++s)
    for (int t = 0; t < 6; ++t)
      if (s != t && index++ % 10 == 0) pairs.push_back({s, t});
  ASSERT_EQ(pairs.size(), 3u);
  const ExperimentResult res = runImitationExperiment(robot.client, robot.sim, RunOptions{}, pairs);
  ASSERT_EQ(res.tasks.size(), 3u);
  for (const auto& t : res.tasks)
    EXPECT_EQ(t.result.outcome, Outcome::kSuccess)
        << "task " << t.source + 1 << " -> " << t.target + 1 << ": " << t.result.reason;
  EXPECT_EQ(res.successes, 3);
}
}  // namespace
}  // namespace apprentice::task_robot

// The teaching loop end to end as a user runs it, on simulators that refuse ground truth:
// teach eval (the experiment of 5.5.4.2 with two demonstrations, from configurations 1 and 2)
// learns that the tape comes first from what the robot saw and carries the task out from
// configuration 4; teach imitate takes a snapshot of a goal as the demonstration. The
// simulators run paced at 1x: the host's perception must not starve the link's heartbeat
// while the arm moves (the firmware's watchdog counts firmware time).
#include <cmath>
#include <filesystem>

#include <google/protobuf/struct.pb.h>
#include <gtest/gtest.h>

#include "common/files.h"
#include "host/robot/camera_setup.h"
#include "host/task/scene.h"
#include "host/task_robot/imitation_experiment.h"
#include "host/task_robot/scene_mapping.h"
#include "tests/cli/report_keys.h"
#include "tests/cli/run_cli.h"

namespace apprentice {
namespace {

namespace fs = std::filesystem;
using test::runCli;

TEST(TeachLoop, TeachEvalLearnsTheTapeFirstFromItsOwnObservationsAndDoesTheTask) {
  const auto r = runCli("teach eval --starts 1,2 --speedup 1 --json");
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  google::protobuf::Struct doc;
  parseJson(r.out, doc, "teach eval output");
  const std::set<std::string> keys = test::keyPaths(r.out);
  const std::set<std::string> expected = test::expectedKeyPaths("teach_eval");
  EXPECT_TRUE(test::missingFrom(expected, keys).empty()) << "missing:\n" << test::missingFrom(expected, keys);
  EXPECT_TRUE(doc.fields().at("tape_first").bool_value());
  const auto& demos = doc.fields().at("demonstrations").list_value();
  ASSERT_EQ(demos.values_size(), 2);
  for (const auto& d : demos.values()) {
    const auto& f = d.struct_value().fields();
    EXPECT_TRUE(f.at("moves_match").bool_value());
    EXPECT_LT(f.at("max_position_error_m").number_value(), 0.01);
    EXPECT_GE(f.at("max_position_error_m").number_value(), 0.0);
    EXPECT_LT(f.at("max_yaw_error_deg").number_value(), 5.0);
  }
  const auto& run = doc.fields().at("run").struct_value().fields();
  EXPECT_TRUE(run.at("success").bool_value()) << r.out;
  EXPECT_LT(run.at("position_error_m").number_value(), 0.01);
  EXPECT_LT(run.at("yaw_error_deg").number_value(), 5.0);
}

TEST(TeachLoop, TeachImitateTakesAGoalImageAsTheDemonstration) {
  const std::string base = ::testing::TempDir() + "/apprentice_imitate_" + std::to_string(::getpid());
  fs::remove_all(base);
  fs::create_directories(base);
  // The goal: configuration 1 with the box moved and turned; its snapshot by the scene camera.
  task::Scene goal = task_robot::imitationScene(0, 0);
  goal.objects[0].pose = task::Pose2{-0.44, -0.18, 0.6};
  writeJsonFile(base + "/goal_scene.json", robot::withArmOutOfView(task_robot::simSceneFor(goal)));
  const auto snap = runCli("camera snap --speedup 1 --scene " + base + "/goal_scene.json --out " + base + "/goal.png");
  ASSERT_EQ(snap.status, 0) << snap.err;
  const auto r = runCli("teach imitate --speedup 1 --json --goal-image " + base + "/goal.png");
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  google::protobuf::Struct doc;
  parseJson(r.out, doc, "teach imitate output");
  const auto& seen = doc.fields().at("goal").list_value();
  ASSERT_EQ(seen.values_size(), 3);
  const auto& box = seen.values(0).struct_value().fields();
  EXPECT_EQ(box.at("object").string_value(), "box");
  EXPECT_NEAR(box.at("x").number_value(), -0.44, 0.005);
  EXPECT_NEAR(box.at("y").number_value(), -0.18, 0.005);
  const auto& run = doc.fields().at("run").struct_value().fields();
  EXPECT_TRUE(run.at("success").bool_value()) << r.out;
  // Scored with the ground truth read after the run.
  for (const auto& o : run.at("objects").list_value().values())
    EXPECT_LT(o.struct_value().fields().at("position_error_m").number_value(), 0.01) << r.out;
  fs::remove_all(base);
}

}  // namespace
}  // namespace apprentice

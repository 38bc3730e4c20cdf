// Task runs with the robot's own eyes on apprentice-firmware --no-ground-truth at 1x: the
// scene camera calibrated and the objects taught once per test process, then
// - a two-object task where someone moves an object after the first plan: the camera sees it
//   off its goal and the run re-plans and recovers, scored with the ground truth revealed
//   after the run;
// - an object that is not on the table: F1, as the thesis classifies it;
// - one task of the imitation experiment with vision, its report and JSON keys;
// - the options and their bad values.
// Every wait is on firmware acks and telemetry, never a sleep.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "common/error.h"
#include "host/cli/report_output.h"
#include "host/task_robot/imitation_experiment.h"
#include "host/task_robot/vision_run.h"
#include "host/task_robot/world_observer.h"
#include "proto/task.pb.h"
#include "tests/cli/report_keys.h"

namespace apprentice::task_robot {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Paced at real time. Unpaced, or at 2x when the simulation cannot keep up and catches up
// in bursts, a host starved of CPU on a loaded machine (perception's OpenCV threads beside
// another test) lets the firmware's 250 ms link watchdog, counted in firmware time, stop a
// motion ("link silent while moving"); at 1x that needs a quarter second of wall-time
// starvation.
robot::SimProcessOptions noGroundTruth() { return simulatorOptions(Perception::kVision, 1.0); }

// Box and block of the robot scene: the box goes where the block stands, the block to a new
// place, so the order matters.
task::Scene twoObjectTask() {
  task::SceneSpec spec = robotSceneSpec();
  spec.mutable_objects()->RemoveLast();
  task::Scene scene = task::sceneFromSpec(spec, "test");
  scene.objects[0].pose = {-0.55, -0.18, 0.0};
  scene.objects[1].pose = {-0.55, 0.02, 0.0};
  scene.objects[0].target = task::Pose2{-0.55, 0.02, 30 * kDeg};
  scene.objects[1].target = task::Pose2{-0.42, -0.12, 90 * kDeg};
  return scene;
}

// The calibration and the models of box, block and tape, made once on a simulator that
// refuses ground truth (configuration 1 of the imitation experiment).
class VisionRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SimulatedRobot robot(noGroundTruth());
    setup_ = std::make_unique<VisionSetup>(setUpVision(robot.sim, simSceneFor(imitationScene(0, 1))));
  }
  static void TearDownTestSuite() { setup_.reset(); }
  static std::unique_ptr<VisionSetup> setup_;
};
std::unique_ptr<VisionSetup> VisionRun::setup_;

TEST_F(VisionRun, RecoversByCameraFromAnObjectMovedMidTaskWithGroundTruthRefused) {
  ASSERT_EQ(setup_->models.size(), 3u);
  const task::Scene scene = twoObjectTask();
  SimulatedRobot robot(noGroundTruth());
  robot.sim.loadScene(simSceneFor(scene));
  EXPECT_THROW(robot.sim.getPoses(), Error);  // the board refuses ground truth during the run

  RunOptions opt;
  opt.max_replans = 2;
  int calls = 0;
  opt.after_execution = [&](int plan_index) {
    ++calls;
    if (plan_index != 0) return;
    // Someone pushes the block 5 cm along y off its goal after the first plan was executed
    // (the sim endpoint's move_object: the arm and the box stay where they are).
    const sim::Scene world = simSceneFor(scene);
    const task::Pose2& goal = *scene.objects[1].target;
    sim::SimRequest push;
    push.mutable_move_object()->set_name("block");
    sim::Pose3* p = push.mutable_move_object()->mutable_pose();
    p->mutable_position_m()->set_x(goal.x_m);
    p->mutable_position_m()->set_y(goal.y_m + 0.05);
    p->mutable_position_m()->set_z(world.objects(1).pose().position_m().z());
    p->set_qw(std::cos(goal.theta_rad / 2));
    p->set_qz(std::sin(goal.theta_rad / 2));
    robot.sim.request(push);
  };
  const RunResult r = runTaskWithVision(robot.link, robot.sim, scene, {}, *setup_, opt);
  std::string listing;
  for (const auto& s : r.steps) listing += std::to_string(s.plan_index) + " " + s.text + "\n";
  for (const auto& e : r.events) listing += e + "\n";
  EXPECT_EQ(r.perception, "vision");
  EXPECT_TRUE(r.perceived_success) << outcomeName(r.outcome) << ": " << r.reason << "\n" << listing;
  EXPECT_TRUE(r.success) << outcomeName(r.outcome) << ": " << r.reason << "\n" << listing;
  EXPECT_EQ(r.plans, 2) << listing;
  EXPECT_EQ(r.replans, 1);
  EXPECT_EQ(calls, 2);
  // The check after the first plan saw the block about 5 cm off; the re-plan moved only it.
  ASSERT_FALSE(r.events.empty()) << listing;
  EXPECT_NE(r.events[0].find("block"), std::string::npos) << listing;
  ASSERT_EQ(r.steps.size(), 6u) << listing;
  EXPECT_EQ(r.steps[4].plan_index, 1);
  EXPECT_EQ(r.steps[4].object, "block");
  // Scored with the ground truth read after the run (revealed), within 1 cm and 5 degrees.
  ASSERT_EQ(r.objects.size(), 2u);
  ASSERT_EQ(r.perceived_objects.size(), 2u);
  for (size_t i = 0; i < r.objects.size(); ++i) {
    EXPECT_TRUE(r.objects[i].within_tolerance) << r.objects[i].name;
    EXPECT_LE(r.objects[i].position_error_m, 0.01) << r.objects[i].name;
    EXPECT_LE(r.objects[i].yaw_error_deg, 5.0) << r.objects[i].name;
    // What the camera saw at the end agrees with the truth within perception's error.
    EXPECT_NEAR(r.perceived_objects[i].final_pose.x_m, r.objects[i].final_pose.x_m, 0.005);
    EXPECT_NEAR(r.perceived_objects[i].final_pose.y_m, r.objects[i].final_pose.y_m, 0.005);
  }
  EXPECT_NO_THROW(robot.sim.getPoses());  // revealed after the run
}

TEST_F(VisionRun, AnObjectTheCameraDoesNotFindIsF1) {
  const task::Scene scene = twoObjectTask();
  SimulatedRobot robot(noGroundTruth());
  // Someone took the block away before the run.
  sim::Scene world = simSceneFor(scene);
  world.mutable_objects()->RemoveLast();
  robot.sim.loadScene(world);
  const RunResult r = runTaskWithVision(robot.link, robot.sim, scene, {}, *setup_);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.outcome, Outcome::kObjectNotFound) << r.reason;
  EXPECT_NE(r.reason.find("'block'"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.steps.empty());
}

TEST(vision_run_experiment, OneTaskOfTheImitationExperimentWithVision) {
  ImitationOptions o;
  o.tasks = {{6, 1}};
  int progress = 0;
  const ImitationReport r = runVisionImitationEvaluation(noGroundTruth(), o, [&](const ExperimentTask&) { ++progress; });
  EXPECT_EQ(progress, 1);
  EXPECT_EQ(r.perception(), "vision");
  ASSERT_EQ(r.runs_size(), 1);
  const TaskRunReport& run = r.runs(0).run();
  EXPECT_EQ(run.perception(), "vision");
  EXPECT_TRUE(run.success()) << run.outcome() << ": " << run.reason().value();
  EXPECT_EQ(r.successes(), 1u);
  EXPECT_EQ(r.table().values(5).list_value().values(0).string_value(), run.outcome());
  ASSERT_EQ(run.objects_size(), 3);
  for (const auto& ob : run.objects()) EXPECT_TRUE(ob.within_tolerance()) << ob.name();
  const auto got = test::keyPaths(cli::reportJson(r));
  const auto want = test::expectedKeyPaths("task_eval_robot");
  EXPECT_EQ(got, want) << "keys not printed any more:\n"
                       << test::missingFrom(want, got) << "keys not printed before:\n" << test::missingFrom(got, want);
}

TEST(vision_run_options, BadPerceptionAndSourcesAreRefused) {
  EXPECT_EQ(parsePerception("vision"), Perception::kVision);
  EXPECT_EQ(parsePerception("ground-truth"), Perception::kGroundTruth);
  try {
    parsePerception("lidar");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--perception"), std::string::npos) << e.what();
  }
  VisionSetupSources s;
  s.models_dir = "/nonexistent/models";
  try {
    checkVisionSetupSources(s);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--models"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent/models"), std::string::npos) << e.what();
  }
  s = {};
  s.calibration_path = "/nonexistent/cal.json";
  EXPECT_THROW(checkVisionSetupSources(s), Error);
  // Each experiment refuses the other perception rather than silently reading ground truth.
  ImitationOptions o;
  o.tasks = {{1, 2}};
  o.perception = Perception::kGroundTruth;
  EXPECT_THROW(runVisionImitationEvaluation(noGroundTruth(), o), Error);
}

}  // namespace
}  // namespace apprentice::task_robot

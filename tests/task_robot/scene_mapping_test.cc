#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "host/task/task_planning.h"
#include "host/task_robot/imitation_experiment.h"
#include "host/task_robot/scene_mapping.h"
#include "proto/task.pb.h"

namespace apprentice::task_robot {
namespace {

constexpr double kDeg = M_PI / 180.0;

task::Scene robotScene() { return task::sceneFromSpec(robotSceneSpec(), "test"); }

TEST(task_robot_mapping, SimSceneHasEveryObjectAsABoxOfItsTypeStandingOnTheTable) {
  task::Scene scene = robotScene();
  scene.objects[1].pose = {-0.45, 0.02, 30 * kDeg};
  const sim::Scene s = simSceneFor(scene);
  ASSERT_EQ(s.objects_size(), 3);
  EXPECT_DOUBLE_EQ(s.table().center_m().z(), 0.0);
  for (int i = 0; i < 3; ++i) {
    const auto& o = s.objects(i);
    const auto& t = scene.typeOf(i);
    EXPECT_EQ(o.name(), scene.objects[i].name);
    EXPECT_EQ(o.shape(), sim::SceneObject::SHAPE_BOX);
    EXPECT_DOUBLE_EQ(o.size_m().x(), t.size_m.x());
    EXPECT_DOUBLE_EQ(o.size_m().y(), t.size_m.y());
    EXPECT_DOUBLE_EQ(o.size_m().z(), t.height_m);
    EXPECT_DOUBLE_EQ(o.pose().position_m().z(), t.height_m / 2);
    EXPECT_NEAR(o.mass_kg(), 400.0 * t.size_m.x() * t.size_m.y() * t.height_m, 1e-12);
    // A printed top face of its own for the camera; plain sides (see printedTopOf).
    EXPECT_EQ(o.texture_top(), printedTopOf(t.name));
    EXPECT_EQ(o.texture_top().rfind("opencv:", 0), 0u) << o.name();
    EXPECT_EQ(o.texture(), "");
  }
  EXPECT_NE(s.objects(0).texture_top(), s.objects(1).texture_top());
  EXPECT_NE(s.objects(1).texture_top(), s.objects(2).texture_top());
  EXPECT_EQ(printedTopOf("unknown type"), "");
  const auto& block = s.objects(1);
  EXPECT_DOUBLE_EQ(block.pose().position_m().x(), -0.45);
  EXPECT_DOUBLE_EQ(block.pose().position_m().y(), 0.02);
  // The quaternion turns the block's x axis by 30 degrees about z; read back through
  // tablePoseOf it is the planner's pose again.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(block.pose().qw(), block.pose().qx(), block.pose().qy(), block.pose().qz())
                   .toRotationMatrix();
  T.translation() << -0.45, 0.02, 0.025;
  const task::Pose2 p = tablePoseOf(T);
  EXPECT_NEAR(p.x_m, -0.45, 1e-12);
  EXPECT_NEAR(p.y_m, 0.02, 1e-12);
  EXPECT_NEAR(p.theta_rad, 30 * kDeg, 1e-12);
  EXPECT_NEAR(tilt_rad(T), 0.0, 1e-9);
}

TEST(task_robot_mapping, RefusesGraspsWiderThanTheJawsAndBadDensity) {
  task::SceneSpec spec = robotSceneSpec();
  spec.mutable_object_types(0)->set_size_y_m(0.09);  // box_side would close across 9 cm
  const task::Scene scene = task::sceneFromSpec(spec, "test");
  try {
    simSceneFor(scene);
    FAIL() << "accepted a 9 cm grasp";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("box_side"), std::string::npos) << e.what();
  }
  SimSceneOptions o;
  o.density_kg_m3 = -1;
  EXPECT_THROW(simSceneFor(robotScene(), o), Error);
  o.density_kg_m3 = NAN;
  EXPECT_THROW(simSceneFor(robotScene(), o), Error);
}

TEST(task_robot_mapping, GraspWidthFollowsTheGraspYaw) {
  const task::Scene scene = robotScene();
  const auto& box = scene.types[scene.objects[0].type];
  ASSERT_EQ(box.grasps.size(), 2u);
  EXPECT_NEAR(graspWidth_m(box, box.grasps[0]), 0.05, 1e-12);  // box_center: across x
  EXPECT_NEAR(graspWidth_m(box, box.grasps[1]), 0.07, 1e-12);  // box_side: across y
}

TEST(task_robot_mapping, GraspTcpClosesAlongTheGraspAxisBelowTheTop) {
  const task::Scene scene = robotScene();
  const auto& box = scene.types[scene.objects[0].type];
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() << -0.5, -0.1, 0.05;  // 10 cm box standing on the table
  // box_center (yaw 0): jaws along the object's x, i.e. 30 degrees in the world.
  const Eigen::Isometry3d a = graspTcp(box, box.grasps[0], pose, 0.025);
  EXPECT_NEAR(a.translation().x(), -0.5, 1e-12);
  EXPECT_NEAR(a.translation().y(), -0.1, 1e-12);
  EXPECT_NEAR(a.translation().z(), 0.10 - 0.025, 1e-12);
  EXPECT_NEAR(a.linear().col(1).dot(Eigen::Vector3d(std::cos(30 * kDeg), std::sin(30 * kDeg), 0)), 1.0, 1e-9);
  EXPECT_NEAR(a.linear().col(2).z(), -1.0, 1e-12);  // tool pointing down
  // box_side (yaw 90): object y = world 120 degrees; the jaw direction is flipped to +x
  // (-60 degrees), the same parallel-jaw grasp with a smaller wrist turn.
  const Eigen::Isometry3d b = graspTcp(box, box.grasps[1], pose, 0.025);
  const Eigen::Vector3d jaw = b.linear().col(1);
  EXPECT_GT(jaw.x(), 0.0);
  EXPECT_NEAR(std::abs(jaw.dot(Eigen::Vector3d(std::cos(120 * kDeg), std::sin(120 * kDeg), 0))), 1.0, 1e-9);
  // A grasp point off the centre moves with the object's yaw.
  task::Grasp off = box.grasps[0];
  off.point_m = Eigen::Vector2d(0.0, 0.02);
  const Eigen::Isometry3d c = graspTcp(box, off, pose, 0.025);
  EXPECT_NEAR(c.translation().x(), -0.5 - 0.02 * std::sin(30 * kDeg), 1e-12);
  EXPECT_NEAR(c.translation().y(), -0.1 + 0.02 * std::cos(30 * kDeg), 1e-12);
  // Depth is capped at half the height.
  EXPECT_NEAR(graspTcp(box, box.grasps[0], pose, 0.5).translation().z(), 0.05, 1e-12);
}

TEST(task_robot_mapping, GoalErrorIsHorizontalAndModuloAHalfTurn) {
  const GoalError e = goalError({-0.5, 0.0, 179 * kDeg}, {-0.5 + 0.003, 0.004, 0.0});
  EXPECT_NEAR(e.position_error_m, 0.005, 1e-12);
  EXPECT_NEAR(e.yaw_error_deg, 1.0, 1e-9);
  EXPECT_NEAR(goalError({0, 0, 100 * kDeg}, {0, 0, 10 * kDeg}).yaw_error_deg, 90.0, 1e-9);
  EXPECT_NEAR(goalError({0, 0, -175 * kDeg}, {0, 0, 170 * kDeg}).yaw_error_deg, 15.0, 1e-9);
}

TEST(task_robot_mapping, ObservesGroundTruthAndNamesMissingObjects) {
  task::Scene scene = robotScene();
  std::vector<sim::ObjectPose> poses;
  const sim::Scene world = simSceneFor(scene);
  for (const auto& o : world.objects()) {
    sim::ObjectPose p;
    p.set_name(o.name());
    *p.mutable_pose() = o.pose();
    poses.push_back(p);
  }
  // A tipped-over tape: 90 degrees about x.
  auto* tp = poses[2].mutable_pose();
  tp->set_qw(std::cos(M_PI / 4));
  tp->set_qx(std::sin(M_PI / 4));
  tp->set_qz(0);
  tp->mutable_position_m()->set_x(-0.42);
  const auto obs = observeObjects(scene, poses);
  ASSERT_EQ(obs.size(), 3u);
  EXPECT_EQ(obs[2].name, "tape");
  EXPECT_NEAR(obs[2].tilt_rad, M_PI / 2, 1e-9);
  EXPECT_NEAR(obs[0].tilt_rad, 0.0, 1e-9);
  updateScenePoses(scene, obs);
  EXPECT_DOUBLE_EQ(scene.objects[2].pose.x_m, -0.42);
  poses.erase(poses.begin() + 1);
  try {
    observeObjects(scene, poses);
    FAIL() << "missing block not noticed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'block'"), std::string::npos) << e.what();
  }
  poses.push_back(sim::ObjectPose());
  poses.back().set_name("block");
  poses.back().mutable_pose()->mutable_position_m()->set_x(NAN);
  EXPECT_THROW(observeObjects(scene, poses), Error);
}

TEST(task_robot_mapping, EveryImitationTaskHasAValidPlanWithinTheArmsReach) {
  const int n = static_cast<int>(imitationConfigurations().size());
  ASSERT_EQ(n, 6);
  int tasks = 0, with_free_location = 0;
  for (int s = 0; s < n; ++s) {
    for (int t = 0; t < n; ++t) {
      if (s == t) continue;
      const task::Scene scene = imitationScene(s, t);
      for (const auto& o : scene.objects) {
        EXPECT_TRUE(o.pose.x_m >= -0.65 && o.pose.x_m <= -0.30 && o.pose.y_m >= -0.30 && o.pose.y_m <= 0.20);
      }
      const task::TaskPlan tp = task::planTask(scene, {}, task::SearchOptions{});
      ASSERT_TRUE(tp.result.found) << s + 1 << " -> " << t + 1 << ": " << tp.reason;
      EXPECT_TRUE(task::validatePlan(*tp.problem, tp.result.steps).valid);
      EXPECT_GE(tp.result.steps.size(), 6u);  // each of the three objects moves
      for (const auto& st : tp.result.steps)
        if (tp.problem->locations().at(st.location).kind == task::LocationKind::kFree) {
          ++with_free_location;
          break;
        }
      ++tasks;
    }
  }
  EXPECT_EQ(tasks, 30);
  // Configuration 1 -> 2 is a cycle of three objects: some task needs a free location.
  EXPECT_GT(with_free_location, 0);
  EXPECT_THROW(imitationScene(0, 6), Error);
  EXPECT_THROW(imitationScene(-1, 0), Error);
}

}  // namespace
}  // namespace apprentice::task_robot

// Predicates from geometry (section 5.3.2), free-space search (5.3.3), mustOccurBefore (5.3.4).
#include "host/task/planning_problem.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/task/test_scenes.h"

namespace apprentice::task {
namespace {
using namespace testing;  // the shared test scenes

Scene pair(bool camera, double neighbour_height, Pose2 neighbour) {
  Scene s;
  s.types = {boxType("small", 0.04, 0.04, 0.05, camera), boxType("other", 0.06, 0.06, neighbour_height)};
  s.workspace = roomyWorkspace();
  s.free_space.max_locations = 0;
  s.objects = {object("a", 0, Pose2{0, 0, 0}, Pose2{0.3, 0.3, 0}), object("b", 1, neighbour)};
  return s;
}

TEST(TaskPredicates, CameraSphereHitsOnlyTallNeighbours) {
  // Fig. 5.9: the camera behind the hand is high up; it hits the tall box, not a short one.
  const Pose2 behind{0, -0.09, 0};
  const PlanningProblem tall(pair(true, 0.20, behind), {});
  const PlanningProblem shorter(pair(true, 0.05, behind), {});
  const PlanningProblem no_camera(pair(false, 0.20, behind), {});
  EXPECT_TRUE(tall.collision(0, 0, 0, 1, 0));
  EXPECT_FALSE(shorter.collision(0, 0, 0, 1, 0));
  EXPECT_FALSE(no_camera.collision(0, 0, 0, 1, 0));
  // At a's target (far away) nothing collides.
  EXPECT_FALSE(tall.collision(0, 1, 0, 1, 0));
}

TEST(TaskPredicates, FingersHitLowNeighbourBesideTheClosingAxis) {
  // Fingers at +-0.032 along x, radius 0.01: a neighbour 5.5 cm away along x is hit,
  // the same neighbour along y is not.
  EXPECT_TRUE(PlanningProblem(pair(false, 0.05, Pose2{0.064, 0, 0}), {}).collision(0, 0, 0, 1, 0));
  EXPECT_FALSE(PlanningProblem(pair(false, 0.05, Pose2{0, 0.064, 0}), {}).collision(0, 0, 0, 1, 0));
}

TEST(TaskPredicates, OverlappingFootprintsCollideForEveryGrasp) {
  const PlanningProblem p(pair(false, 0.01, Pose2{0.03, 0.03, 0.3}), {});
  EXPECT_TRUE(p.collision(0, 0, 0, 1, 0));
  EXPECT_TRUE(p.collision(1, 0, 0, 0, 0));
}

TEST(TaskPredicates, GraspableFollowsReachAndWristLimit) {
  Scene s = pair(false, 0.05, Pose2{0.3, -0.3, 0});
  s.workspace.base_m = Eigen::Vector2d(0, -0.5);
  s.workspace.reach_min_m = 0.2;
  s.workspace.reach_max_m = 0.6;
  s.workspace.wrist_yaw_limit_rad = M_PI / 4;
  // Bearing from the base to (0, 0) is 90 degrees: hand yaw 90 is fine, 0 is not.
  s.objects[0].pose = Pose2{0, 0, M_PI / 2};
  s.objects[0].target = Pose2{0, 0.05, 0};
  PlanningProblem p(s, {});
  EXPECT_TRUE(p.graspable(0, 0, 0));
  EXPECT_FALSE(p.graspable(0, 1, 0));  // the wrist would turn 90 degrees
  s.objects[0].target = Pose2{0, 0.05, M_PI / 2};
  EXPECT_TRUE(PlanningProblem(s, {}).graspable(0, 1, 0));
  s.objects[0].target = Pose2{0, 0.15, M_PI / 2};  // 0.65 m from the base: out of reach
  EXPECT_FALSE(PlanningProblem(s, {}).graspable(0, 1, 0));
  const double bearing = std::atan2(0.5, 0.15);  // in reach and wrist range...
  s.objects[0].target = Pose2{0.15, 0, bearing};
  EXPECT_TRUE(PlanningProblem(s, {}).graspable(0, 1, 0));
  s.workspace.x_max_m = 0.1;  // ...but outside the table rectangle
  EXPECT_FALSE(PlanningProblem(s, {}).graspable(0, 1, 0));
}

TEST(TaskPredicates, FreeSpaceSearchPicksFewestCollisions) {
  Scene s = cubeScene(2, true);
  s.objects = {object("a", 0, Pose2{0.03, 0.05, 0}, Pose2{0.09, 0.05, 0}),
               object("b", 0, Pose2{0.09, 0.05, 0}, Pose2{0.03, 0.05, 0})};
  const PlanningProblem p(s, {});
  // Grid 5 cm and 60 degrees over 0.25 x 0.10: 6 x 3 points x 6 angles at most.
  EXPECT_GT(p.freeSpaceCandidates().size(), 0u);
  EXPECT_LE(p.freeSpaceCandidates().size(), 108u);
  for (size_t k = 1; k < p.freeSpaceCandidates().size(); ++k)
    EXPECT_LE(p.freeSpaceCandidates()[k - 1].collisions, p.freeSpaceCandidates()[k].collisions);
  ASSERT_EQ(p.freeLocations().size(), 2u);
  const Location& f1 = p.locations()[p.freeLocations()[0]];
  EXPECT_EQ(f1.name, "free1");
  EXPECT_EQ(f1.kind, LocationKind::kFree);
  // The best candidate is collision-free here and lies on the empty right-hand side.
  EXPECT_EQ(p.freeSpaceCandidates()[0].collisions, 0);
  EXPECT_GE(f1.pose.x_m, 0.15 - 1e-9);
  // The two free locations do not overlap each other.
  const Location& f2 = p.locations()[p.freeLocations()[1]];
  EXPECT_FALSE(footprintsOverlap(f1.pose, s.types[0].size_m, f2.pose, s.types[0].size_m));
  // Every object may use them.
  EXPECT_EQ(p.slotOf(0, p.freeLocations()[0]), 2);
  EXPECT_EQ(p.slotOf(1, p.freeLocations()[1]), 3);
}

TEST(TaskPredicates, MustOccurBeforeFromOrdersDropsMetOnes) {
  Scene s;
  s.types = {boxType("cube", 0.04, 0.04, 0.05)};
  s.workspace = roomyWorkspace();
  s.free_space.max_locations = 0;
  s.objects = {object("a", 0, Pose2{0, 0, 0}, Pose2{0.2, 0, 0}),
               object("b", 0, Pose2{0, 0.2, 0}, Pose2{0.2, 0.2, 0}),
               object("c", 0, Pose2{0, 0.4, 0}, Pose2{0, 0.4, 0})};  // already at its target
  const PlanningProblem p(s, {{0, 1}, {2, 0}});
  EXPECT_EQ(p.initialSlot(2), 1);
  ASSERT_EQ(p.constraints().size(), 1u);  // c before a is already met
  const MustOccurBefore& m = p.constraints()[0];
  EXPECT_EQ(p.locations()[m.location_before].name, "loc_a_t");
  EXPECT_EQ(p.locations()[m.location_after].name, "loc_b_t");
  // Orders on objects without targets are refused.
  s.objects[1].target.reset();
  EXPECT_THROW(PlanningProblem(s, {{0, 1}}), Error);
}

}  // namespace
}  // namespace apprentice::task

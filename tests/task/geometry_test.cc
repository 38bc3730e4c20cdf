#include "host/task/geometry.h"

#include <cmath>

#include <gtest/gtest.h>

namespace apprentice::task {
namespace {

TEST(TaskGeometry, WrapsAngles) {
  EXPECT_NEAR(wrapAngle_deg(190), -170, 1e-12);
  EXPECT_NEAR(wrapAngle_deg(-180), 180, 1e-12);
  EXPECT_NEAR(wrapAngle_deg(720 + 45), 45, 1e-12);
  EXPECT_NEAR(wrapAngle_rad(3 * M_PI / 2), -M_PI / 2, 1e-12);
}

TEST(TaskGeometry, ToWorldRotatesThenTranslates) {
  const Eigen::Vector2d p = toWorld(Pose2{1, 2, M_PI / 2}, Eigen::Vector2d(1, 0));
  EXPECT_NEAR(p.x(), 1, 1e-12);
  EXPECT_NEAR(p.y(), 3, 1e-12);
}

TEST(TaskGeometry, FootprintOverlapUsesOrientation) {
  const Eigen::Vector2d s(0.10, 0.02);  // a long thin footprint
  // Side by side, 5 cm apart along y: parallel strips do not touch...
  EXPECT_FALSE(footprintsOverlap(Pose2{0, 0, 0}, s, Pose2{0, 0.05, 0}, s));
  // ...but rotated by 90 degrees the second one reaches down across the first.
  EXPECT_TRUE(footprintsOverlap(Pose2{0, 0, 0}, s, Pose2{0, 0.05, M_PI / 2}, s));
  // Touching edges is not an overlap; a hair closer is.
  EXPECT_FALSE(footprintsOverlap(Pose2{0, 0, 0}, s, Pose2{0.10, 0, 0}, s));
  EXPECT_TRUE(footprintsOverlap(Pose2{0, 0, 0}, s, Pose2{0.0999, 0, 0}, s));
  // Diamond vs square: separated only along the diamond's own axis.
  const Eigen::Vector2d sq(0.1, 0.1);
  EXPECT_FALSE(footprintsOverlap(Pose2{0, 0, 0}, sq, Pose2{0.1208, 0, M_PI / 4}, sq));
  EXPECT_TRUE(footprintsOverlap(Pose2{0, 0, 0}, sq, Pose2{0.12, 0, M_PI / 4}, sq));
}

TEST(TaskGeometry, SphereBoxTestIsThreeDimensional) {
  const Eigen::Vector2d s(0.1, 0.1);
  const Pose2 at{0, 0, 0};
  // A sphere 1 cm beside the box side hits at low altitude...
  EXPECT_TRUE(sphereIntersectsBox(Eigen::Vector3d(0.06, 0, 0.02), 0.015, at, s, 0.05));
  // ...and misses when the box is short and the sphere flies above it (fig. 5.8).
  EXPECT_FALSE(sphereIntersectsBox(Eigen::Vector3d(0.0, 0, 0.10), 0.04, at, s, 0.05));
  EXPECT_TRUE(sphereIntersectsBox(Eigen::Vector3d(0.0, 0, 0.10), 0.04, at, s, 0.20));
  // Rotation of the box matters: a corner region.
  EXPECT_FALSE(sphereIntersectsBox(Eigen::Vector3d(0.08, 0, 0.02), 0.015, at, s, 0.05));
  EXPECT_TRUE(sphereIntersectsBox(Eigen::Vector3d(0.08, 0, 0.02), 0.015, Pose2{0, 0, M_PI / 4}, s,
                                  0.05));
}

}  // namespace
}  // namespace apprentice::task

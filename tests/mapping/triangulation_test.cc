#include "host/mapping/triangulation.h"

#include <cmath>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/common/expect_error.h"

namespace apprentice::mapping {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = M_PI / 180;

BearingRay rayTowards(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double error_rad = 0) {
  const Eigen::Vector2d d = to - from;
  return {from, std::atan2(d.y(), d.x()) + error_rad};
}

TEST(Triangulation, TwoRaysMeetWhereTheyCross) {
  const Triangulation t = triangulate({{{0, 0}, 45 * kDeg}, {{2, 0}, 135 * kDeg}});
  ASSERT_TRUE(t.valid) << t.reason;
  EXPECT_TRUE(t.reason.empty());
  EXPECT_NEAR(t.position_m.x(), 1, 1e-12);
  EXPECT_NEAR(t.position_m.y(), 1, 1e-12);
  EXPECT_NEAR(t.rms_miss_m, 0, 1e-12);
  EXPECT_NEAR(t.widest_crossing_rad, 90 * kDeg, 1e-12);
  EXPECT_EQ(t.rays, 2);
}

TEST(Triangulation, ManyExactRaysGiveTheExactPoint) {
  const Eigen::Vector2d object(3.0, 2.0);
  std::vector<BearingRay> rays;
  for (const Eigen::Vector2d& at : {Eigen::Vector2d(0, 0), Eigen::Vector2d(5, -1),
                                    Eigen::Vector2d(6, 4), Eigen::Vector2d(-1, 3)})
    rays.push_back(rayTowards(at, object));
  const Triangulation t = triangulate(rays);
  ASSERT_TRUE(t.valid) << t.reason;
  EXPECT_NEAR((t.position_m - object).norm(), 0, 1e-9);
  EXPECT_EQ(t.rays, 4);
}

TEST(Triangulation, LeastSquaresPointOfThreeMissingRays) {
  // Cameras looking along the lines x = 0, y = 0 and x + y = 3, which meet in no one point.
  const double s = std::sqrt(0.5);
  const Triangulation t = triangulate({{{0, -5}, 90 * kDeg},                 // x = 0
                                       {{-5, 0}, 0},                         // y = 0
                                       {{3 + 5 * s, -5 * s}, 135 * kDeg}});  // x + y = 3
  ASSERT_TRUE(t.valid) << t.reason;
  // Normal equations: (I - d d^T) summed = [1.5 0.5; 0.5 1.5]; right side = [1.5, 1.5]; so
  // p = (0.75, 0.75), at distance 0.75 from the first two lines and 1.5/sqrt(2) from the third.
  EXPECT_NEAR(t.position_m.x(), 0.75, 1e-12);
  EXPECT_NEAR(t.position_m.y(), 0.75, 1e-12);
  EXPECT_NEAR(t.rms_miss_m, std::sqrt((0.75 * 0.75 * 2 + 1.125) / 3), 1e-12);
}

TEST(Triangulation, DetectionRaysAddTheBearingToTheHeading) {
  const BearingRay r = rayOfDetection({1, 2, M_PI / 2}, -M_PI / 2);
  EXPECT_EQ(r.origin_m, Eigen::Vector2d(1, 2));
  EXPECT_NEAR(r.bearing_rad, 0, 1e-12);
  // A robot at (0, 0) facing +y sees the object 45 degrees to its right, one at (2, 0) facing
  // +x sees it 135 degrees to its left: both rays pass through (1, 1).
  const Triangulation t = triangulate(
      {rayOfDetection({0, 0, M_PI / 2}, -45 * kDeg), rayOfDetection({2, 0, 0}, 135 * kDeg)});
  ASSERT_TRUE(t.valid) << t.reason;
  EXPECT_NEAR((t.position_m - Eigen::Vector2d(1, 1)).norm(), 0, 1e-12);
}

TEST(Triangulation, RefusesNearParallelRays) {
  // Seen twice from 10 cm apart along the same bearing: no position.
  const Triangulation same = triangulate({{{0, 0}, 0}, {{0, 0.1}, 0}});
  EXPECT_FALSE(same.valid);
  EXPECT_THAT(same.reason, HasSubstr("parallel"));
  // Two cameras looking at each other lie on one line: parallel as lines.
  const Triangulation facing = triangulate({{{0, 0}, 0}, {{4, 0}, M_PI}});
  EXPECT_FALSE(facing.valid);
  EXPECT_THAT(facing.reason, HasSubstr("parallel"));
  // Rays 3 degrees apart: refused at the default 5 degrees, accepted at 2.
  const std::vector<BearingRay> narrow = {{{0, 0}, 0}, {{0, -1}, 3 * kDeg}};
  const Triangulation refused = triangulate(narrow);
  EXPECT_FALSE(refused.valid);
  EXPECT_NEAR(refused.widest_crossing_rad, 3 * kDeg, 1e-12);
  TriangulationParams loose;
  loose.min_crossing_angle_rad = 2 * kDeg;
  const Triangulation accepted = triangulate(narrow, loose);
  ASSERT_TRUE(accepted.valid) << accepted.reason;
  EXPECT_NEAR(accepted.position_m.y(), 0, 1e-9);
  EXPECT_NEAR(accepted.position_m.x(), 1 / std::tan(3 * kDeg), 1e-9);
}

TEST(Triangulation, RefusesAPointBehindTheCameras) {
  // The lines cross at (1, -1), behind both cameras: the rays diverge.
  const Triangulation t = triangulate({{{0, 0}, 135 * kDeg}, {{2, 0}, 45 * kDeg}});
  EXPECT_FALSE(t.valid);
  EXPECT_THAT(t.reason, HasSubstr("behind"));
}

TEST(Triangulation, OneRayIsNotEnough) {
  EXPECT_FALSE(triangulate({}).valid);
  const Triangulation one = triangulate({{{0, 0}, 0}});
  EXPECT_FALSE(one.valid);
  EXPECT_THAT(one.reason, HasSubstr("two"));
  EXPECT_EQ(one.rays, 1);
}

TEST(Triangulation, RejectsBadInput) {
  test::expectErrorNaming([] { triangulate({{{0, 0}, 0}, {{1, std::nan("")}, 1}}); }, "ray 1");
  TriangulationParams bad;
  bad.min_crossing_angle_rad = 0;
  EXPECT_THROW(triangulate({{{0, 0}, 0}, {{1, 0}, 1}}, bad), Error);
}

TEST(Triangulation, ErrorShrinksWithMoreViews) {
  // An object at (4, 3) seen from random places 2 to 5 m away, bearings with 1 degree of
  // noise (sigma): the mean position error falls as views are added.
  const Eigen::Vector2d object(4, 3);
  std::mt19937 rng(64);
  std::normal_distribution<double> noise(0, 1 * kDeg);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), range(2, 5);
  double previous = 1e9;
  const int views[] = {2, 4, 8, 16};
  for (int n : views) {
    double sum = 0;
    int used = 0;
    for (int trial = 0; trial < 400; ++trial) {
      std::vector<BearingRay> rays;
      for (int k = 0; k < n; ++k) {
        const double a = angle(rng), r = range(rng);
        rays.push_back(rayTowards(object + r * Eigen::Vector2d(std::cos(a), std::sin(a)), object,
                                  noise(rng)));
      }
      const Triangulation t = triangulate(rays);
      if (!t.valid) continue;  // two rays that happened to be near parallel
      sum += (t.position_m - object).norm();
      ++used;
    }
    ASSERT_GT(used, 300) << n << " views";
    const double mean = sum / used;
    EXPECT_LT(mean, previous * 0.85) << n << " views";
    previous = mean;
  }
  // With 16 views and 1 degree of noise the object is within a few centimetres.
  EXPECT_LT(previous, 0.03);
}

}  // namespace
}  // namespace apprentice::mapping

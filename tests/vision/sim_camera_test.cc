#include <gtest/gtest.h>

#include "sim/camera/codid_benchmark.h"
#include "sim/camera/pinhole_renderer.h"
#include "sim/camera/simulated_camera.h"

namespace apprentice::sim::camera {
namespace {

cv::Mat solid(cv::Scalar c) { return cv::Mat(16, 16, CV_8UC3, c); }

TEST(vision_PinholeRenderer, BoxLandsWhereItProjectsAndOccludes) {
  PinholeCamera cam = PinholeCamera::lookAt({0, -0.6, 0.3}, {0, 0, 0.05}, 300, 300, 160, 120);
  RenderScene s;
  s.table.cloth = solid({128, 128, 128});
  TexturedObject near_box, far_box;
  near_box.name = "near";
  near_box.size_m = {0.06, 0.06, 0.15};
  near_box.front = solid({0, 0, 255});
  near_box.world_from_object.translation() = Eigen::Vector3d(0, -0.1, 0.075);
  far_box = near_box;
  far_box.name = "far";
  far_box.front = solid({255, 0, 0});
  far_box.size_m = {0.2, 0.06, 0.2};
  far_box.world_from_object.translation() = Eigen::Vector3d(0, 0.0, 0.1);
  s.objects = {far_box, near_box};
  RenderOptions o;
  o.noise_sigma = 0;
  o.blur_sigma_px = 0;
  auto out = render(s, cam, Lighting::ceilingFluorescent(), o);
  ASSERT_EQ(out.bgr.size(), cv::Size(160, 120));
  // The near box's front centre projects to a pixel showing the near box (index 1), red.
  const Eigen::Vector2d c = cam.project(Eigen::Vector3d(0, -0.13, 0.075));
  const cv::Point p(int(c.x()), int(c.y()));
  EXPECT_EQ(out.object_index.at<int16_t>(p), 1);
  const cv::Vec3b px = out.bgr.at<cv::Vec3b>(p);
  EXPECT_GT(px[2], 100);
  EXPECT_LT(px[0], 20);
  // The far box is visible beside the near one but hidden behind it: fewer pixels than alone.
  const int far_visible = cv::countNonZero(out.object_index == 0);
  RenderScene alone = s;
  alone.objects = {far_box};
  auto a = render(alone, cam, Lighting::ceilingFluorescent(), o);
  EXPECT_GT(far_visible, 100);
  EXPECT_LT(far_visible, cv::countNonZero(a.object_index == 0));
  // The table is grey under the (slightly cool) ceiling light; the bulb makes it warm (R > B).
  const cv::Vec3b table0 = out.bgr.at<cv::Vec3b>(115, 5);
  auto warm = render(s, cam, Lighting::sideBulb(), o);
  const cv::Vec3b table1 = warm.bgr.at<cv::Vec3b>(115, 5);
  EXPECT_NEAR(table0[0], table0[2], 10);
  EXPECT_GT(table1[2], table1[0] + 5);
}

TEST(vision_SimulatedCamera, RendersTheMovedObject) {
  PinholeCamera cam = PinholeCamera::lookAt({0, -0.6, 0.3}, {0, 0, 0.05}, 300, 300, 160, 120);
  RenderScene s;
  TexturedObject can;
  can.name = "can";
  can.shape = Shape::kCylinder;
  can.size_m = {0.06, 0.06, 0.1};
  can.front = solid({20, 200, 20});
  s.objects = {can};
  SimulatedCamera sc(s, cam, Lighting::ceilingFluorescent());
  EXPECT_TRUE(sc.setPose("can", Eigen::Isometry3d(Eigen::Translation3d(0.1, 0, 0.05))));
  EXPECT_FALSE(sc.setPose("nothing", Eigen::Isometry3d::Identity()));
  cv::Mat f;
  ASSERT_TRUE(sc.grab(f));
  const Eigen::Vector2d c = cam.project(Eigen::Vector3d(0.1, -0.03, 0.05));
  EXPECT_EQ(sc.lastObjectIndex().at<int16_t>(int(c.y()), int(c.x())), 0);
  EXPECT_EQ(f.size(), cv::Size(160, 120));
}

TEST(vision_CodidBenchmark, SmallSetHasTheShapeOfCodidAndIsSeedable) {
  CodidOptions o;
  o.arrangements = 1;
  o.seed = 4;
  auto b = generateCodid(o);
  ASSERT_EQ(b.training.size(), 10u);
  ASSERT_EQ(b.distractors.size(), 4u);
  ASSERT_EQ(b.tests.size(), 2u);
  EXPECT_EQ(b.tests[0].lighting, 0);
  EXPECT_EQ(b.tests[1].lighting, 1);
  for (const auto& t : b.tests) {
    EXPECT_EQ(t.bgr.size(), cv::Size(320, 200));
    ASSERT_EQ(t.targets.size(), 10u);
    for (const auto& lb : t.targets) EXPECT_GE(lb.visible_px, 80) << lb.name;
  }
  for (const auto& t : b.training) EXPECT_GT(cv::countNonZero(t.mask), 300) << t.name;
  auto again = generateCodid(o);
  EXPECT_EQ(cv::norm(again.tests[0].bgr, b.tests[0].bgr, cv::NORM_L1), 0.0);
  o.seed = 5;
  auto other = generateCodid(o);
  EXPECT_GT(cv::norm(other.tests[0].bgr, b.tests[0].bgr, cv::NORM_L1), 0.0);
  o.texture_dir = "/nonexistent";
  EXPECT_THROW(generateCodid(o), std::runtime_error);
}

}  // namespace
}  // namespace apprentice::sim::camera

// What the window draws: projections with the calibration, and the markers where the points
// project.
#include "host/teleop/teleop_view.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tests/common/expect_error.h"
#include "tests/teleop/test_camera.h"

namespace apprentice::teleop {
namespace {

using test::followingCamera;

cv::Vec3b bgr(const cv::Scalar& s) {
  return cv::Vec3b(static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2]));
}

TEST(TeleopView, ProjectsWithTheCalibrationAndDropsPointsBehindTheCamera) {
  const auto cam = followingCamera();
  const Eigen::Isometry3d& T = *cam.base_from_camera;
  const Eigen::Vector3d on_axis = T * Eigen::Vector3d(0, 0, 1.0);
  const Eigen::Vector3d right = T * Eigen::Vector3d(0.1, 0, 1.0);  // 0.1 m right at 1 m: 80 px at f 800
  const Eigen::Vector3d behind = T * Eigen::Vector3d(0, 0, -1.0);
  const auto px = projectToImage(cam, {on_axis, right, behind});
  ASSERT_TRUE(px[0] && px[1]);
  EXPECT_NEAR(px[0]->x, 320, 1e-9);
  EXPECT_NEAR(px[0]->y, 240, 1e-9);
  EXPECT_NEAR(px[1]->x, 400, 1e-9);
  EXPECT_FALSE(px[2].has_value());
  // Radial distortion moves an off-axis point as OpenCV's model says (k1 < 0: inwards).
  const auto d = projectToImage(followingCamera(-0.2), {right});
  EXPECT_NEAR(d[0]->x, 320 + 80 * (1 - 0.2 * 0.01), 1e-9);
}

TEST(TeleopView, DrawsTheToolTrailPathAndTargetWhereTheyProject) {
  const auto cam = followingCamera();
  const cv::Mat frame(cam.height_px, cam.width_px, CV_8UC3, cv::Scalar(128, 128, 128));
  ViewContent c;
  c.tool_m = Eigen::Vector3d(0.50, -0.05, 0.20);
  c.trail_m = {{0.40, -0.20, 0.10}, {0.45, -0.20, 0.10}};
  c.intended_m = {{0.40, 0.10, 0.30}, {0.65, 0.10, 0.30}};
  c.target_m = Eigen::Vector3d(0.60, -0.15, 0.20);
  c.status = {"t 1.0 s", "keys"};
  const cv::Mat view = drawTeleopView(frame, cam, c);
  ASSERT_EQ(view.rows, frame.rows + kStatusPanelPx);
  ASSERT_EQ(view.cols, frame.cols);
  auto at = [&](const Eigen::Vector3d& p) {
    const auto px = projectToImage(cam, {p});
    return view.at<cv::Vec3b>(cvRound(px[0]->y), cvRound(px[0]->x));
  };
  EXPECT_EQ(at(*c.tool_m), bgr(kToolColour));
  EXPECT_EQ(at({0.425, -0.20, 0.10}), bgr(kTrailColour));
  EXPECT_EQ(at({0.525, 0.10, 0.30}), bgr(kIntendedColour));
  EXPECT_EQ(at({0.60, -0.15, 0.20}), cv::Vec3b(128, 128, 128));  // the target is a ring round it
  // The status panel holds text.
  cv::Mat panel;
  cv::cvtColor(view(cv::Rect(0, frame.rows, frame.cols, kStatusPanelPx)), panel, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(panel > 150), 20);
  // The frame itself is left as it was.
  EXPECT_EQ(frame.at<cv::Vec3b>(0, 0), cv::Vec3b(128, 128, 128));
}

TEST(TeleopView, NoToolYetDrawsNoToolAndBadFramesAreRefused) {
  const auto cam = followingCamera();
  const cv::Mat frame(cam.height_px, cam.width_px, CV_8UC3, cv::Scalar(128, 128, 128));
  const cv::Mat view = drawTeleopView(frame, cam, ViewContent{});
  cv::Mat mask;
  cv::inRange(view, kToolColour, kToolColour, mask);
  EXPECT_EQ(cv::countNonZero(mask), 0);
  apprentice::test::expectErrorNaming([&] { drawTeleopView(cv::Mat(), cam, {}); }, "8-bit BGR");
  apprentice::test::expectErrorNaming([&] { drawTeleopView(cv::Mat(4, 4, CV_8UC1), cam, {}); }, "8-bit BGR");
}

}  // namespace
}  // namespace apprentice::teleop
